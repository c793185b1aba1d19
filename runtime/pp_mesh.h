/* pp_mesh.h: skinned triangle meshes as the runtime sees them (decoded data).
 *
 * A pp_mesh is plain arrays; who owns them is said where a mesh is produced (the
 * importer, the Draco decoder, a fixture). Attributes are per vertex; joints index
 * the skeleton; weights of a vertex sum to 1. Packs store meshes Draco-compressed in
 * PP_SECTION_MESH sections; decoding lives in an optional module (pp_draco.h).
 */
#ifndef PP_MESH_H
#define PP_MESH_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_mesh {
    const char *name;
    uint32_t vertex_count;
    uint32_t index_count;          /* multiple of 3 */
    float *positions;              /* [vertex_count * 3] bind-pose, model space */
    float *normals;                /* [vertex_count * 3] or NULL */
    float *uvs;                    /* [vertex_count * 2] or NULL */
    uint16_t *joints;              /* [vertex_count * 4] or NULL (rigid / unskinned) */
    float *weights;                /* [vertex_count * 4] or NULL */
    uint8_t *colors;               /* [vertex_count * 4] RGBA or NULL */
    uint32_t *indices;             /* [index_count] */
    int32_t texture;               /* index of the texture in the owner, -1 none */
    int32_t rigid_joint;           /* unskinned mesh parented to this joint, -1 none */
} pp_mesh;

#ifdef __cplusplus
}
#endif
#endif
