/* pp_phone_server.h: the phone bridge's server: HTTPS page + WSS pose stream (libwebsockets).
 *
 * Purpose
 *   Serves the phone page (web/phone/) and the WebSocket endpoint (subprotocol
 *   "puppetphone", messages in schemas/phone.md) over TLS, pairs phones by a one-time
 *   token shown as a URL and a QR code (libqrencode), and turns the streams of up to
 *   `controllers` phones into one pose for the viewer (pp_phone_server_step), through the
 *   checked link of tools/phone/pp_phone_proto.h.
 *
 * Pairing
 *   The URL carries ?t=TOKEN (32 hex digits, random). A WebSocket handshake with the
 *   current TOKEN takes a free controller slot, consumes the token (a new one is printed
 *   for the next phone) and receives `welcome 1 SESSION SLOT`; the page reconnects with
 *   ?s=SESSION (same slot, when it is free). Anything else is refused at the handshake and
 *   counted (refused_token, refused_busy). Token comparisons are constant time.
 *
 * Certificate
 *   With cert_path/key_path NULL: DIR/puppetphone-cert.pem and -key.pem under
 *   $XDG_CONFIG_HOME/puppetphone (else ~/.config/puppetphone), generated on first use
 *   (ECDSA P-256, self-signed, names: localhost, the host name, host.local, 127.0.0.1,
 *   ::1 and the machine's IPv4 addresses) and reused; regenerated when the address of the
 *   URL (the listen address, or for 0.0.0.0 the first LAN address) is not among its names.
 *
 * Which phone drives
 *   The active slot keeps driving while its touch is down; otherwise a phone that reports
 *   its touch down takes over, else the active one stays while it streams, else the slot
 *   with the most recent accepted pose.
 *
 * Ownership and threading: pp_phone_server_create allocates the server (libc allocator)
 *   and the lws context; destroy frees both. Single-threaded: service and step are called
 *   from the viewer's loop and never block longer than asked.
 */
#ifndef PP_PHONE_SERVER_H
#define PP_PHONE_SERVER_H

#include "pp_phone_proto.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_PHONE_MAX_CONTROLLERS 8

typedef struct pp_phone_server_desc {
    const char *listen_or_null;   /* "ADDR[:PORT]"; NULL: 127.0.0.1:8443. PORT 0: any free port */
    const char *cert_path, *key_path; /* both or neither; NULL: generated (see top) */
    const char *web_dir;          /* the page's folder (index.html, phone.js) */
    const char *site_dir_or_null; /* served at /ar/: the WebAssembly page (make web -> build-web/site) */
    uint32_t controllers;         /* 1..PP_PHONE_MAX_CONTROLLERS; 0: 1 */
    bool quiet;                   /* no URL / QR on stdout */
    bool no_qr;                   /* URL only */
} pp_phone_server_desc;

typedef struct pp_phone_server pp_phone_server;

/* PP_ERR_INVALID_ARGUMENT (bad listen address, controllers), PP_ERR_IO (cert, socket) with
 * a message naming the thing and the fix. On failure *out is NULL. */
pp_result pp_phone_server_create(const pp_phone_server_desc *desc, pp_phone_server **out, pp_diag *diag);
void pp_phone_server_destroy(pp_phone_server *server);

/* Handles network events; waits at most timeout_ms (0: does not wait). */
void pp_phone_server_service(pp_phone_server *server, int timeout_ms);

/* What the HUD shows about the phones. */
typedef struct pp_phone_hud {
    uint32_t connected, controllers;
    int32_t active_slot;          /* -1: none */
    pp_phone_mode mode;
    pp_phone_status status;
    double rate_hz, latency_ms, rtt_ms, jitter_ms, delay_ms;
    uint64_t drops;
    bool touch;
} pp_phone_hud;

/* The pose to use at time now (CLOCK_MONOTONIC s; a steady step clock that follows the
 * wall within a few ms): false while no phone has sent one. Also schedules pings and the
 * state messages the page shows (on the wall clock). out->time is not set. */
bool pp_phone_server_step(pp_phone_server *server, double now, pp_phone_sample *out, pp_phone_hud *hud_or_null);

/* Tells the phones the character's state (shown on the page). */
void pp_phone_server_set_character(pp_phone_server *server, const char *state_or_null, bool held);

/* One HUD line, e.g. "phone 1/1 6dof 60 Hz, latency 23 ms, rtt 4 ms, drops 0". */
size_t pp_phone_hud_format(const pp_phone_hud *hud, char *buf, size_t cap);

/* The pairing URL (with the current token) and its QR code: width x width modules,
 * row-major, 1 = dark (for a HUD that draws it). Pointers stay valid until the token
 * changes (the next pairing) or destroy. */
const char *pp_phone_server_url(const pp_phone_server *server);
const uint8_t *pp_phone_server_qr(const pp_phone_server *server, uint32_t *out_width);
uint16_t pp_phone_server_port(const pp_phone_server *server);

/* All counters (every link that ever connected) as one JSON object on one line. */
typedef struct pp_phone_server_counters {
    pp_phone_counters links;
    uint64_t connects, disconnects, refused_token, refused_busy, refused_version, pairings;
} pp_phone_server_counters;
void pp_phone_server_get_counters(const pp_phone_server *server, pp_phone_server_counters *out);
size_t pp_phone_counters_json(const pp_phone_server_counters *c, char *buf, size_t cap);

#ifdef __cplusplus
}
#endif
#endif
