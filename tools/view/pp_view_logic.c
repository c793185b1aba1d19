/* pp_view_logic.c: input -> phone pose -> trace, HUD text (no GL). See pp_view_logic.h. */
#define _POSIX_C_SOURCE 200809L
#include "pp_view_logic.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static bool finite3(pp_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

pp_result pp_view_logic_init(pp_view_logic *logic, const pp_view_logic_desc *desc_or_null) {
    memset(logic, 0, sizeof *logic);
    pp_view_logic_desc d;
    memset(&d, 0, sizeof d);
    if (desc_or_null) d = *desc_or_null;
    if (!finite3(d.position) || !isfinite(d.yaw) || !isfinite(d.pitch) || !isfinite(d.move_speed) ||
        !isfinite(d.look_speed) || !isfinite(d.scroll_step))
        return PP_ERR_INVALID_ARGUMENT;
    if (d.position.x == 0.0f && d.position.y == 0.0f && d.position.z == 0.0f) {
        d.position = pp_v3(0.0f, 1.2f, -1.0f);
        if (d.yaw == 0.0f && d.pitch == 0.0f) d.yaw = PP_PI;
    }
    if (d.move_speed <= 0.0f) d.move_speed = 1.5f;
    if (d.look_speed <= 0.0f) d.look_speed = 0.004f;
    if (d.scroll_step <= 0.0f) d.scroll_step = 0.1f;
    logic->desc = d;
    logic->position = d.position;
    logic->yaw = d.yaw;
    logic->pitch = pp_clampf(d.pitch, -PP_VIEW_MAX_PITCH, PP_VIEW_MAX_PITCH);
    return PP_OK;
}

void pp_view_logic_free(pp_view_logic *logic) {
    free(logic->record);
    logic->record = NULL;
    logic->record_len = logic->record_cap = 0;
    logic->recording = false;
}

pp_quat pp_view_logic_orientation(const pp_view_logic *logic) {
    pp_quat qy = pp_quat_axis_angle(pp_v3(0, 1, 0), logic->yaw);
    pp_quat qx = pp_quat_axis_angle(pp_v3(1, 0, 0), logic->pitch);
    return pp_quat_normalize(pp_quat_mul(qy, qx));
}

pp_vec3 pp_view_logic_forward(const pp_view_logic *logic) {
    return pp_quat_rotate(pp_view_logic_orientation(logic), pp_v3(0, 0, -1));
}

static void record_append(pp_view_logic *logic, const char *text, size_t n) {
    if (logic->record_oom) return;
    if (logic->record_len + n + 1 > logic->record_cap) {
        size_t cap = logic->record_cap ? logic->record_cap * 2 : 1u << 14;
        while (cap < logic->record_len + n + 1) cap *= 2;
        char *p = (char *)realloc(logic->record, cap);
        if (!p) {
            logic->record_oom = true;
            return;
        }
        logic->record = p;
        logic->record_cap = cap;
    }
    memcpy(logic->record + logic->record_len, text, n);
    logic->record_len += n;
    logic->record[logic->record_len] = '\0';
}

void pp_view_logic_record_start(pp_view_logic *logic) {
    logic->recording = true;
    logic->record_oom = false;
    logic->record_len = 0;
    logic->record_samples = 0;
    if (logic->record) logic->record[0] = '\0';
    logic->record_t0 = logic->time;
}

char *pp_view_logic_record_stop(pp_view_logic *logic, uint32_t *out_sample_count) {
    char *text = logic->record_samples > 0 && !logic->record_oom ? logic->record : NULL;
    if (out_sample_count) *out_sample_count = text ? logic->record_samples : 0;
    if (!text) free(logic->record);
    logic->record = NULL;
    logic->record_len = logic->record_cap = 0;
    logic->record_samples = 0;
    logic->recording = false;
    return text;
}

pp_result pp_view_logic_step(pp_view_logic *logic, const pp_view_input *in, float dt, pp_phone_sample *out) {
    if (!(dt > 0.0f) || !isfinite(dt) || !isfinite(in->mouse_dx) || !isfinite(in->mouse_dy) ||
        !isfinite(in->scroll))
        return PP_ERR_INVALID_ARGUMENT;
    const pp_view_logic_desc *d = &logic->desc;
    /* Look: moving the mouse right turns right (clockwise seen from above = -yaw). */
    logic->yaw -= in->mouse_dx * d->look_speed;
    logic->yaw = fmodf(logic->yaw, 2.0f * PP_PI);
    logic->pitch = pp_clampf(logic->pitch - in->mouse_dy * d->look_speed, -PP_VIEW_MAX_PITCH, PP_VIEW_MAX_PITCH);
    /* Move in the heading frame. */
    pp_vec3 fwd = pp_v3(-sinf(logic->yaw), 0.0f, -cosf(logic->yaw));
    pp_vec3 right = pp_v3(cosf(logic->yaw), 0.0f, -sinf(logic->yaw));
    pp_vec3 move = pp_v3(0, 0, 0);
    uint32_t k = in->keys_down;
    if (k & PP_VIEW_KEY_W) move = pp_v3_add(move, fwd);
    if (k & PP_VIEW_KEY_S) move = pp_v3_sub(move, fwd);
    if (k & PP_VIEW_KEY_D) move = pp_v3_add(move, right);
    if (k & PP_VIEW_KEY_A) move = pp_v3_sub(move, right);
    if (k & PP_VIEW_KEY_E) move.y += 1.0f;
    if (k & PP_VIEW_KEY_Q) move.y -= 1.0f;
    float speed = d->move_speed * ((k & PP_VIEW_KEY_SHIFT) ? 3.0f : 1.0f);
    if (pp_v3_len(move) > 0.0f) move = pp_v3_scale(pp_v3_normalize(move), speed * dt);
    logic->position = pp_v3_add(logic->position, move);
    if (logic->position.y < PP_VIEW_MIN_HEIGHT) logic->position.y = PP_VIEW_MIN_HEIGHT;
    /* Touch and stick length. */
    logic->touch = in->left_button;
    if (logic->touch) {
        logic->extension += in->scroll * d->scroll_step;
        if (logic->extension < -10.0f) logic->extension = -10.0f;
        if (logic->extension > 10.0f) logic->extension = 10.0f;
    } else {
        logic->extension = 0.0f;
    }
    if (in->toggle_help) logic->show_help = !logic->show_help;
    logic->time += (double)dt;

    pp_phone_sample s;
    s.time = logic->time;
    s.orientation = pp_view_logic_orientation(logic);
    s.position = pp_v3_add(logic->position, pp_v3_scale(pp_view_logic_forward(logic), logic->extension));
    s.touch = logic->touch;
    *out = s;

    pp_result r = PP_OK;
    if (in->toggle_record) {
        if (logic->recording) {
            /* The host stops (it owns the file); here only the flag flips. */
            logic->recording = false;
        } else {
            pp_view_logic_record_start(logic);
        }
    }
    if (logic->recording) {
        char line[256];
        size_t n = pp_view_trace_line(line, sizeof line, s.time - logic->record_t0, &s);
        record_append(logic, line, n);
        if (logic->record_oom) {
            logic->recording = false;
            r = PP_ERR_OUT_OF_MEMORY;
        } else {
            logic->record_samples++;
        }
    }
    return r;
}

void pp_view_logic_set_phone(pp_view_logic *logic, const pp_phone_sample *s) {
    pp_vec3 f = pp_quat_rotate(pp_quat_normalize(s->orientation), pp_v3(0, 0, -1));
    logic->position = s->position;
    logic->pitch = pp_clampf(asinf(pp_clampf(f.y, -1.0f, 1.0f)), -PP_VIEW_MAX_PITCH, PP_VIEW_MAX_PITCH);
    /* forward = (-sin yaw cos pitch, sin pitch, -cos yaw cos pitch) */
    if (fabsf(f.x) + fabsf(f.z) > 1e-6f) logic->yaw = atan2f(-f.x, -f.z);
    logic->touch = s->touch;
    logic->time = s->time;
}

size_t pp_view_trace_line(char *buf, size_t cap, double time, const pp_phone_sample *s) {
    int n = snprintf(buf, cap, "%.5f %.5f %.5f %.5f %.6f %.6f %.6f %.6f %d\n", time, (double)s->position.x,
                     (double)s->position.y, (double)s->position.z, (double)s->orientation.x,
                     (double)s->orientation.y, (double)s->orientation.z, (double)s->orientation.w,
                     s->touch ? 1 : 0);
    if (n < 0 || (size_t)n >= cap) return 0;
    return (size_t)n;
}

const char *pp_view_trace_header(void) {
    return "# recorded by puppet-view\npuppet-trace 1\n# time px py pz qx qy qz qw touch\n";
}

pp_result pp_view_trace_write(const char *path, const char *body, pp_diag *diag) {
    char tmp[4096];
    int n = snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    if (n < 0 || (size_t)n >= sizeof tmp)
        return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "%s: path too long", path);
    FILE *f = fopen(tmp, "wb");
    if (!f) return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "%s: cannot create: %s", path, strerror(errno));
    const char *h = pp_view_trace_header();
    bool ok = fwrite(h, 1, strlen(h), f) == strlen(h);
    if (body) ok = ok && fwrite(body, 1, strlen(body), f) == strlen(body);
    ok = (fflush(f) == 0) && ok;
    ok = (fclose(f) == 0) && ok;
    if (!ok || rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "%s: cannot write: %s", path, strerror(e));
    }
    return PP_OK;
}

const char *pp_view_help_text(void) {
    return "PUPPET-VIEW: YOU ARE THE PHONE\n"
           "MOUSE (RIGHT BUTTON OR TAB)  LOOK\n"
           "W A S D  MOVE   Q E  DOWN/UP   SHIFT  FAST\n"
           "LEFT BUTTON  TOUCH: GRAB THE PUPPET\n"
           "SCROLL  STICK LENGTH (WHILE HELD)\n"
           "R  RECORD TRACE   H  HELP   ESC  QUIT\n";
}

static size_t add(char *buf, size_t cap, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static size_t add(char *buf, size_t cap, size_t len, const char *fmt, ...) {
    if (len + 1 >= cap) return len;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf + len, cap - len, fmt, ap);
    va_end(ap);
    if (n < 0) return len;
    if ((size_t)n >= cap - len) return cap - 1;
    return len + (size_t)n;
}

size_t pp_view_hud_format(const pp_view_hud *h, char *buf, size_t cap) {
    if (cap == 0) return 0;
    buf[0] = '\0';
    size_t n = 0;
    if (h->state_or_null)
        n = add(buf, cap, n, "state %s  %.2f s%s\n", h->state_or_null, (double)h->time_in_state, h->held ? "  HELD" : "");
    else if (h->clip_or_null)
        n = add(buf, cap, n, "clip %s\n", h->clip_or_null);
    if (h->p_dim > 0) {
        n = add(buf, cap, n, "p");
        for (uint32_t i = 0; i < h->p_dim && i < 3; ++i) n = add(buf, cap, n, " %.3f", (double)h->p[i]);
        n = add(buf, cap, n, "\nu %.2f m/s %.2f m  u' %.2f %.2f%s\n", (double)h->u[0], (double)h->u[1],
                (double)h->u_projected[0], (double)h->u_projected[1], h->inside ? "" : "  OUTSIDE");
        n = add(buf, cap, n, "speed factor %.2f\n", (double)h->speed_factor);
    }
    if (h->foot_skate_cm_s >= 0.0f) n = add(buf, cap, n, "foot skate %.1f cm/s (1 s)\n", (double)h->foot_skate_cm_s);
    if (h->frame_ms >= 0.0f)
        n = add(buf, cap, n, "frame %.1f ms (update %.2f ms)\n", (double)h->frame_ms, (double)h->update_ms);
    if (h->pointing && !h->held) n = add(buf, cap, n, "touch to grab\n");
    if (h->recording) n = add(buf, cap, n, "REC\n");
    if (h->message_or_null && h->message_or_null[0]) n = add(buf, cap, n, "%s\n", h->message_or_null);
    return n;
}

void pp_view_skate_init(pp_view_skate *m, float window_seconds) {
    memset(m, 0, sizeof *m);
    m->window = window_seconds > 0.0f ? window_seconds : 1.0f;
}

void pp_view_skate_add(pp_view_skate *m, const pp_vec3 *feet, const bool *contact, uint32_t foot_count, float dt) {
    if (foot_count > 4) foot_count = 4;
    if (!(dt > 0.0f) || !isfinite(dt)) return;
    m->now += (double)dt;
    if (m->has_prev) {
        float sum = 0.0f;
        uint32_t n = 0;
        for (uint32_t i = 0; i < foot_count; ++i) {
            if (!contact[i] || !m->prev_contact[i]) continue;
            float dx = feet[i].x - m->prev[i].x, dz = feet[i].z - m->prev[i].z;
            sum += sqrtf(dx * dx + dz * dz) / dt;
            ++n;
        }
        if (n > 0) {
            if (m->count == PP_VIEW_SKATE_CAP) { /* full: drop the oldest */
                m->head = (m->head + 1) % PP_VIEW_SKATE_CAP;
                m->count--;
            }
            uint32_t slot = (m->head + m->count) % PP_VIEW_SKATE_CAP;
            m->speed[slot] = sum / (float)n;
            m->time[slot] = m->now;
            m->count++;
        }
    }
    /* Age out samples older than the window. */
    while (m->count > 0 && m->time[m->head] <= m->now - (double)m->window + 1e-9) {
        m->head = (m->head + 1) % PP_VIEW_SKATE_CAP;
        m->count--;
    }
    for (uint32_t i = 0; i < foot_count; ++i) {
        m->prev[i] = feet[i];
        m->prev_contact[i] = contact[i];
    }
    m->has_prev = true;
}

float pp_view_skate_mean_cm_s(const pp_view_skate *m) {
    if (m->count == 0) return -1.0f;
    double s = 0.0;
    for (uint32_t i = 0; i < m->count; ++i) s += m->speed[(m->head + i) % PP_VIEW_SKATE_CAP];
    return (float)(s / m->count * 100.0);
}
