/* pp_phone_server.c: see pp_phone_server.h. libwebsockets (TLS via OpenSSL), OpenSSL for
 * the certificate, libqrencode for the pairing code. */
#define _DEFAULT_SOURCE
#include "pp_phone_server.h"

#include <libwebsockets.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <qrencode.h>

#include <arpa/inet.h>
#include <errno.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define TOKEN_HEX 32
#define PING_PERIOD_S 0.5
#define STATE_PERIOD_S 0.1
#define RESERVE_TIMEOUT_S 5.0

typedef struct slot {
    bool reserved;             /* handshake accepted, not yet established */
    bool connected;
    double reserved_at;
    struct lws *wsi;
    char session[TOKEN_HEX + 1];
    pp_phone_link link;
    bool link_live;            /* link holds a stream (connected or just released) */
    double next_ping, next_state;
    uint32_t pings_sent;
    /* outgoing messages waiting for WRITEABLE */
    bool want_welcome, want_ping, want_state, want_bye;
    char ping_msg[64];
    const char *bye_reason;
    /* incoming message assembly */
    char rx[PP_PHONE_MAX_MESSAGE + 1];
    size_t rx_len;
    bool rx_over;
    double last_pose_at;
    double latency_s;          /* of the pose last handed out (state messages) */
} slot;

typedef struct session_data { /* lws per-connection user data */
    int slot;                  /* -1: none */
} session_data;

struct pp_phone_server {
    pp_phone_server_desc desc;
    struct lws_context *ctx;
    struct lws_protocols protocols[3];
    struct lws_http_mount mount, site_mount;
    struct lws_protocol_vhost_options mime[5];
    char web_dir[4096], site_dir[4096], cert[4096], key[4096], iface[64];
    char url_host[128];
    int port;
    char token[TOKEN_HEX + 1];
    char url[512];
    uint8_t *qr;
    uint32_t qr_width;
    slot slots[PP_PHONE_MAX_CONTROLLERS];
    int active;
    double now;
    pp_phone_server_counters counters; /* links: of links that are gone */
    char state[64];
    bool held;
};

/* ---- small helpers ----------------------------------------------------------------- */

static double mono_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static bool random_hex(char out[TOKEN_HEX + 1]) {
    unsigned char b[TOKEN_HEX / 2];
    if (RAND_bytes(b, (int)sizeof b) != 1) return false;
    static const char hex[] = "0123456789abcdef";
    for (size_t i = 0; i < sizeof b; ++i) {
        out[2 * i] = hex[b[i] >> 4];
        out[2 * i + 1] = hex[b[i] & 15];
    }
    out[TOKEN_HEX] = '\0';
    return true;
}

static bool token_equal(const char *a, const char *b) {
    if (strlen(a) != TOKEN_HEX || strlen(b) != TOKEN_HEX) return false;
    return CRYPTO_memcmp(a, b, TOKEN_HEX) == 0;
}

/* ---- QR ------------------------------------------------------------------------------ */

static void print_qr(const pp_phone_server *s) {
    if (!s->qr) return;
    const int w = (int)s->qr_width, q = 2; /* quiet zone */
    /* two module rows per text line with half blocks, light background */
    for (int y = -q; y < w + q; y += 2) {
        fputs("  ", stdout);
        for (int x = -q; x < w + q; ++x) {
            bool top = y >= 0 && y < w && x >= 0 && x < w && s->qr[y * w + x];
            bool bot = y + 1 >= 0 && y + 1 < w && x >= 0 && x < w && s->qr[(y + 1) * w + x];
            fputs(top && bot ? " " : top ? "\xe2\x96\x84" : bot ? "\xe2\x96\x80" : "\xe2\x96\x88", stdout);
        }
        fputc('\n', stdout);
    }
}

static bool new_token(pp_phone_server *s) {
    if (!random_hex(s->token)) return false;
    snprintf(s->url, sizeof s->url, "https://%s:%d/?t=%s", s->url_host, s->port, s->token);
    free(s->qr);
    s->qr = NULL;
    s->qr_width = 0;
    QRcode *code = QRcode_encodeString(s->url, 0, QR_ECLEVEL_L, QR_MODE_8, 1);
    if (code) {
        s->qr = (uint8_t *)malloc((size_t)code->width * (size_t)code->width);
        if (s->qr) {
            s->qr_width = (uint32_t)code->width;
            for (int i = 0; i < code->width * code->width; ++i) s->qr[i] = code->data[i] & 1;
        }
        QRcode_free(code);
    }
    if (!s->desc.quiet) {
        printf("phone: open %s\n", s->url);
        if (s->desc.site_dir_or_null)
            printf("phone: the AR page (WebAssembly, no desktop needed): https://%s:%d/ar/\n", s->url_host, s->port);
        if (!s->desc.no_qr) print_qr(s);
        fflush(stdout);
    }
    return true;
}

/* ---- certificate ----------------------------------------------------------------------- */

static bool add_ext(X509 *crt, int nid, const char *value) {
    X509V3_CTX v3;
    X509V3_set_ctx_nodb(&v3);
    X509V3_set_ctx(&v3, crt, crt, NULL, NULL, 0);
    X509_EXTENSION *ex = X509V3_EXT_conf_nid(NULL, &v3, nid, value);
    if (!ex) return false;
    int ok = X509_add_ext(crt, ex, -1);
    X509_EXTENSION_free(ex);
    return ok == 1;
}

static bool write_pem_atomic(const char *path, bool key, EVP_PKEY *pk, X509 *crt) {
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) return false;
    if (key) (void)fchmod(fileno(f), 0600);
    int ok = key ? PEM_write_PrivateKey(f, pk, NULL, NULL, 0, NULL, NULL) : PEM_write_X509(f, crt);
    if (fclose(f) != 0) ok = 0;
    if (!ok || rename(tmp, path) != 0) {
        remove(tmp);
        return false;
    }
    return true;
}

static pp_result generate_cert(const char *cert_path, const char *key_path, const char *extra_ip, pp_diag *diag) {
    char host[256] = "localhost";
    if (gethostname(host, sizeof host) != 0) snprintf(host, sizeof host, "localhost");
    host[sizeof host - 1] = '\0';
    char san[2048];
    int n = snprintf(san, sizeof san, "DNS:localhost,DNS:%s,DNS:%s.local,IP:127.0.0.1,IP:::1", host, host);
    struct ifaddrs *ifs = NULL;
    if (getifaddrs(&ifs) == 0) {
        for (struct ifaddrs *i = ifs; i; i = i->ifa_next) {
            if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
            char ip[INET_ADDRSTRLEN];
            inet_ntop(AF_INET, &((struct sockaddr_in *)(void *)i->ifa_addr)->sin_addr, ip, sizeof ip);
            if (!strcmp(ip, "127.0.0.1")) continue;
            if (n > 0 && (size_t)n < sizeof san - 64) n += snprintf(san + n, sizeof san - (size_t)n, ",IP:%s", ip);
        }
        freeifaddrs(ifs);
    }
    if (extra_ip && extra_ip[0] && strcmp(extra_ip, "0.0.0.0") && n > 0 && (size_t)n < sizeof san - 64 &&
        !strstr(san, extra_ip))
        n += snprintf(san + n, sizeof san - (size_t)n, ",IP:%s", extra_ip);
    EVP_PKEY *pk = EVP_EC_gen("P-256");
    X509 *crt = X509_new();
    bool ok = pk && crt;
    if (ok) {
        unsigned char serial[12];
        RAND_bytes(serial, (int)sizeof serial);
        serial[0] &= 0x7f;
        BIGNUM *bn = BN_bin2bn(serial, (int)sizeof serial, NULL);
        ok = bn && BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(crt)) != NULL;
        BN_free(bn);
        ok = ok && X509_set_version(crt, 2) == 1;
        ok = ok && X509_gmtime_adj(X509_getm_notBefore(crt), -3600) && X509_gmtime_adj(X509_getm_notAfter(crt), 825L * 86400L);
        X509_NAME *name = X509_get_subject_name(crt);
        char cn[300];
        snprintf(cn, sizeof cn, "PuppetPhone %s", host);
        ok = ok && X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, (const unsigned char *)cn, -1, -1, 0) == 1;
        ok = ok && X509_set_issuer_name(crt, name) == 1 && X509_set_pubkey(crt, pk) == 1;
        ok = ok && add_ext(crt, NID_basic_constraints, "critical,CA:TRUE") &&
             add_ext(crt, NID_key_usage, "critical,digitalSignature,keyCertSign") &&
             add_ext(crt, NID_ext_key_usage, "serverAuth") && add_ext(crt, NID_subject_alt_name, san);
        ok = ok && X509_sign(crt, pk, EVP_sha256()) > 0;
        ok = ok && write_pem_atomic(key_path, true, pk, NULL) && write_pem_atomic(cert_path, false, NULL, crt);
    }
    X509_free(crt);
    EVP_PKEY_free(pk);
    if (!ok)
        return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "cannot generate the certificate %s (OpenSSL or file error: %s)",
                           cert_path, strerror(errno));
    return PP_OK;
}

/* true when the PEM at path is readable and names ip (or ip is empty/any) */
static bool cert_usable(const char *cert_path, const char *key_path, const char *ip) {
    if (access(key_path, R_OK) != 0) return false;
    FILE *f = fopen(cert_path, "r");
    if (!f) return false;
    X509 *crt = PEM_read_X509(f, NULL, NULL, NULL);
    fclose(f);
    if (!crt) return false;
    bool ok = X509_cmp_current_time(X509_get0_notAfter(crt)) > 0;
    if (ok && ip[0] && strcmp(ip, "0.0.0.0")) ok = X509_check_ip_asc(crt, ip, 0) == 1;
    X509_free(crt);
    return ok;
}

static pp_result ensure_cert(pp_phone_server *s, pp_diag *diag) {
    if (s->desc.cert_path || s->desc.key_path) {
        if (!s->desc.cert_path || !s->desc.key_path)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "--cert and --key go together");
        snprintf(s->cert, sizeof s->cert, "%s", s->desc.cert_path);
        snprintf(s->key, sizeof s->key, "%s", s->desc.key_path);
        if (access(s->cert, R_OK) != 0 || access(s->key, R_OK) != 0)
            return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "cannot read %s or %s", s->cert, s->key);
        return PP_OK;
    }
    char dir[4000];
    const char *xdg = getenv("XDG_CONFIG_HOME"), *home = getenv("HOME");
    if (xdg && xdg[0]) snprintf(dir, sizeof dir, "%s/puppetphone", xdg);
    else if (home && home[0]) snprintf(dir, sizeof dir, "%s/.config/puppetphone", home);
    else return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "no HOME or XDG_CONFIG_HOME for the certificate; use --cert/--key");
    char parent[4000];
    snprintf(parent, sizeof parent, "%s", dir);
    char *slash = strrchr(parent, '/');
    if (slash && slash != parent) {
        *slash = '\0';
        mkdir(parent, 0700);
    }
    if (mkdir(dir, 0700) != 0 && errno != EEXIST)
        return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "cannot create %s: %s", dir, strerror(errno));
    snprintf(s->cert, sizeof s->cert, "%s/puppetphone-cert.pem", dir);
    snprintf(s->key, sizeof s->key, "%s/puppetphone-key.pem", dir);
    /* the address phones will use: the listen address, or the LAN address picked for 0.0.0.0 */
    if (cert_usable(s->cert, s->key, s->url_host)) return PP_OK;
    pp_result r = generate_cert(s->cert, s->key, s->url_host, diag);
    if (r == PP_OK && !s->desc.quiet) printf("phone: generated a self-signed certificate %s\n", s->cert);
    return r;
}

/* ---- sending ---------------------------------------------------------------------------- */

static int send_text(struct lws *wsi, const char *text) {
    unsigned char buf[LWS_PRE + 256];
    size_t n = strlen(text);
    if (n > 255) n = 255;
    memcpy(buf + LWS_PRE, text, n);
    return lws_write(wsi, buf + LWS_PRE, n, LWS_WRITE_TEXT) < (int)n ? -1 : 0;
}

static int on_writeable(pp_phone_server *s, slot *sl) {
    char msg[160];
    if (sl->want_bye) {
        sl->want_bye = false;
        snprintf(msg, sizeof msg, "bye %s", sl->bye_reason ? sl->bye_reason : "closed");
        send_text(sl->wsi, msg);
        lws_close_reason(sl->wsi, LWS_CLOSE_STATUS_POLICY_VIOLATION, (unsigned char *)"bye", 3);
        return -1;
    }
    if (sl->want_welcome) {
        sl->want_welcome = false;
        snprintf(msg, sizeof msg, "welcome %d %s %d", PP_PHONE_PROTOCOL_VERSION, sl->session, (int)(sl - s->slots));
        if (send_text(sl->wsi, msg)) return -1;
    } else if (sl->want_ping) {
        sl->want_ping = false;
        if (send_text(sl->wsi, sl->ping_msg)) return -1;
    } else if (sl->want_state) {
        sl->want_state = false;
        const pp_phone_link *l = &sl->link;
        snprintf(msg, sizeof msg, "state %s %d %.1f %.1f %llu %d %.1f", s->state[0] ? s->state : "-", s->held ? 1 : 0,
                 l->rtt_s * 1e3, l->rate_hz, (unsigned long long)pp_phone_counters_drops(&l->counters),
                 (int)(sl - s->slots) == s->active ? 1 : 0, sl->latency_s * 1e3);
        if (send_text(sl->wsi, msg)) return -1;
    }
    if (sl->want_welcome || sl->want_ping || sl->want_state || sl->want_bye) lws_callback_on_writable(sl->wsi);
    return 0;
}

/* ---- the protocol callback ------------------------------------------------------------- */

static void retire_link(pp_phone_server *s, slot *sl) {
    if (sl->link_live) pp_phone_counters_add(&s->counters.links, &sl->link.counters);
    sl->link_live = false;
}

static int handshake(pp_phone_server *s, struct lws *wsi, session_data *pss) {
    char t[80] = "", ss[80] = "";
    const char *tv = lws_get_urlarg_by_name(wsi, "t=", t, (int)sizeof t);
    const char *sv = lws_get_urlarg_by_name(wsi, "s=", ss, (int)sizeof ss);
    const uint32_t n = s->desc.controllers;
    int free_slot = -1;
    for (uint32_t i = 0; i < n; ++i)
        if (!s->slots[i].connected && !s->slots[i].reserved) { free_slot = (int)i; break; }
    int pick = -1;
    bool pairing = false;
    if (sv) {
        for (uint32_t i = 0; i < n; ++i)
            if (s->slots[i].session[0] && token_equal(sv, s->slots[i].session)) {
                if (s->slots[i].connected || s->slots[i].reserved) { s->counters.refused_busy++; return 1; }
                pick = (int)i;
            }
    }
    if (pick < 0 && tv && token_equal(tv, s->token)) {
        if (free_slot < 0) { s->counters.refused_busy++; return 1; }
        pick = free_slot;
        pairing = true;
    }
    if (pick < 0) {
        s->counters.refused_token++;
        return 1;
    }
    slot *sl = &s->slots[pick];
    retire_link(s, sl);
    if (pairing) {
        /* the slot's old session (another phone) is forgotten */
        if (!random_hex(sl->session)) return 1;
        s->counters.pairings++;
        new_token(s);
    }
    sl->reserved = true;
    sl->reserved_at = s->now;
    pss->slot = pick;
    return 0;
}

static int callback_phone(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in, size_t len) {
    pp_phone_server *s = (pp_phone_server *)lws_context_user(lws_get_context(wsi));
    session_data *pss = (session_data *)user;
    switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION:
        if (!s || !pss) return 1;
        pss->slot = -1;
        return handshake(s, wsi, pss);
    case LWS_CALLBACK_ESTABLISHED: {
        if (!s || !pss || pss->slot < 0) return -1;
        slot *sl = &s->slots[pss->slot];
        sl->reserved = false;
        sl->connected = true;
        sl->wsi = wsi;
        pp_phone_link_init(&sl->link, s->now);
        sl->link_live = true;
        sl->rx_len = 0;
        sl->rx_over = false;
        sl->next_ping = s->now;
        sl->next_state = s->now;
        sl->pings_sent = 0;
        sl->want_welcome = true;
        sl->want_ping = sl->want_state = sl->want_bye = false;
        sl->last_pose_at = -1.0;
        s->counters.connects++;
        lws_callback_on_writable(wsi);
        return 0;
    }
    case LWS_CALLBACK_RECEIVE: {
        if (!s || !pss || pss->slot < 0) return -1;
        slot *sl = &s->slots[pss->slot];
        if (lws_is_first_fragment(wsi)) {
            sl->rx_len = 0;
            sl->rx_over = false;
        }
        if (!sl->rx_over) {
            if (len > sizeof sl->rx - sl->rx_len) {
                sl->rx_over = true;
            } else {
                memcpy(sl->rx + sl->rx_len, in, len);
                sl->rx_len += len;
            }
        }
        if (!lws_is_final_fragment(wsi) || lws_remaining_packet_payload(wsi) > 0) return 0;
        const double now = mono_now();
        pp_phone_event ev;
        if (sl->rx_over) {
            char big[PP_PHONE_MAX_MESSAGE + 1];
            memset(big, 'x', sizeof big);
            ev = pp_phone_link_receive(&sl->link, big, sizeof big, now, NULL, NULL);
        } else if (lws_frame_is_binary(wsi)) {
            ev = pp_phone_link_receive(&sl->link, "\x01", 1, now, NULL, NULL); /* text frames only */
        } else {
            ev = pp_phone_link_receive(&sl->link, sl->rx, sl->rx_len, now, NULL, NULL);
        }
        sl->rx_len = 0;
        sl->rx_over = false;
        if (ev == PP_PHONE_EVENT_POSE) sl->last_pose_at = now;
        if (ev == PP_PHONE_EVENT_BAD_VERSION) {
            s->counters.refused_version++;
            sl->want_bye = true;
            sl->bye_reason = "version";
            lws_callback_on_writable(wsi);
        }
        return 0;
    }
    case LWS_CALLBACK_SERVER_WRITEABLE:
        if (!s || !pss || pss->slot < 0) return -1;
        return on_writeable(s, &s->slots[pss->slot]);
    case LWS_CALLBACK_CLOSED: {
        if (!s || !pss || pss->slot < 0) return 0;
        slot *sl = &s->slots[pss->slot];
        pp_phone_link_release(&sl->link);
        sl->connected = false;
        sl->reserved = false;
        sl->wsi = NULL;
        s->counters.disconnects++;
        pss->slot = -1;
        return 0;
    }
    default: return 0;
    }
}

/* ---- create / service / step --------------------------------------------------------- */

static pp_result parse_listen(pp_phone_server *s, const char *spec, pp_diag *diag) {
    snprintf(s->iface, sizeof s->iface, "127.0.0.1");
    s->port = 8443;
    if (!spec) return PP_OK;
    char buf[128];
    if (strlen(spec) >= sizeof buf) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "--listen: too long");
    snprintf(buf, sizeof buf, "%s", spec);
    char *colon = strrchr(buf, ':');
    if (colon) {
        *colon = '\0';
        char *end = NULL;
        long p = strtol(colon + 1, &end, 10);
        if (end == colon + 1 || *end || p < 0 || p > 65535)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "--listen %s: port must be 0..65535", spec);
        s->port = (int)p;
    }
    if (buf[0]) {
        struct in_addr a;
        if (inet_pton(AF_INET, buf, &a) != 1)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "--listen %s: want an IPv4 address like 0.0.0.0 or 192.168.1.20[:PORT]", spec);
        snprintf(s->iface, sizeof s->iface, "%.63s", buf);
    }
    return PP_OK;
}

/* the host to put in the URL: the listen address, or for 0.0.0.0 the first LAN IPv4 */
static void pick_url_host(pp_phone_server *s) {
    snprintf(s->url_host, sizeof s->url_host, "%s", s->iface);
    if (strcmp(s->iface, "0.0.0.0")) return;
    snprintf(s->url_host, sizeof s->url_host, "127.0.0.1");
    struct ifaddrs *ifs = NULL;
    if (getifaddrs(&ifs) != 0) return;
    for (struct ifaddrs *i = ifs; i; i = i->ifa_next) {
        if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
        char ip[INET_ADDRSTRLEN];
        inet_ntop(AF_INET, &((struct sockaddr_in *)(void *)i->ifa_addr)->sin_addr, ip, sizeof ip);
        if (!strncmp(ip, "127.", 4)) continue;
        snprintf(s->url_host, sizeof s->url_host, "%s", ip);
        break;
    }
    freeifaddrs(ifs);
}

pp_result pp_phone_server_create(const pp_phone_server_desc *desc, pp_phone_server **out, pp_diag *diag) {
    *out = NULL;
    pp_phone_server *s = (pp_phone_server *)calloc(1, sizeof *s);
    if (!s) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    s->desc = *desc;
    if (s->desc.controllers == 0) s->desc.controllers = 1;
    s->active = -1;
    s->now = mono_now();
    pp_result r = PP_OK;
    if (s->desc.controllers > PP_PHONE_MAX_CONTROLLERS)
        r = pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "--controllers wants 1..%d", PP_PHONE_MAX_CONTROLLERS);
    if (r == PP_OK) r = parse_listen(s, desc->listen_or_null, diag);
    if (r == PP_OK && (!desc->web_dir || access(desc->web_dir, R_OK) != 0))
        r = pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "the phone page folder %s is missing (web/phone in the source tree)",
                        desc->web_dir ? desc->web_dir : "(none)");
    if (r == PP_OK && desc->site_dir_or_null && access(desc->site_dir_or_null, R_OK) != 0)
        r = pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "the web site folder %s is missing (make web builds build-web/site)",
                        desc->site_dir_or_null);
    if (r == PP_OK) {
        pick_url_host(s);
        r = ensure_cert(s, diag);
    }
    if (r != PP_OK) {
        free(s);
        return r;
    }
    snprintf(s->web_dir, sizeof s->web_dir, "%s", desc->web_dir);
    lws_set_log_level(LLL_ERR, NULL);
    s->protocols[0] = (struct lws_protocols){"http", lws_callback_http_dummy, 0, 0, 0, NULL, 0};
    s->protocols[1] = (struct lws_protocols){"puppetphone", callback_phone, sizeof(session_data), 512, 0, NULL, 0};
    memset(&s->mount, 0, sizeof s->mount);
    s->mount.mountpoint = "/";
    s->mount.mountpoint_len = 1;
    s->mount.origin = s->web_dir;
    s->mount.def = "index.html";
    s->mount.origin_protocol = LWSMPRO_FILE;
    /* the WebAssembly page (issue 13) at /ar/, with the types libwebsockets does not know
     * (it refuses to serve a file of an unknown type) */
    static const char *const types[][2] = {{".wasm", "application/wasm"}, {".pack", "application/octet-stream"},
                                           {".yaml", "text/yaml; charset=utf-8"}, {".trace", "text/plain; charset=utf-8"},
                                           {".glsl", "text/plain; charset=utf-8"}};
    memset(s->mime, 0, sizeof s->mime);
    for (size_t i = 0; i < sizeof s->mime / sizeof s->mime[0]; ++i) {
        s->mime[i].next = i + 1 < sizeof s->mime / sizeof s->mime[0] ? &s->mime[i + 1] : NULL;
        s->mime[i].name = types[i][0];
        s->mime[i].value = types[i][1];
    }
    s->mount.extra_mimetypes = s->mime;
    if (desc->site_dir_or_null) {
        snprintf(s->site_dir, sizeof s->site_dir, "%s", desc->site_dir_or_null);
        memset(&s->site_mount, 0, sizeof s->site_mount);
        s->site_mount.mountpoint = "/ar";
        s->site_mount.mountpoint_len = 3;
        s->site_mount.origin = s->site_dir;
        s->site_mount.def = "index.html";
        s->site_mount.origin_protocol = LWSMPRO_FILE;
        s->site_mount.extra_mimetypes = s->mime;
        s->mount.mount_next = &s->site_mount;
    }
    struct lws_context_creation_info info;
    memset(&info, 0, sizeof info);
    info.port = s->port;
    info.iface = s->iface;
    info.protocols = s->protocols;
    info.mounts = &s->mount;
    info.options = LWS_SERVER_OPTION_DO_SSL_GLOBAL_INIT | LWS_SERVER_OPTION_DISABLE_IPV6;
    info.alpn = "http/1.1"; /* WebSocket upgrades the classic way on every browser */
    info.ssl_cert_filepath = s->cert;
    info.ssl_private_key_filepath = s->key;
    /* a file is sent a buffer per writable callback: lws's default 4 kB took 125 rounds of
     * the caller's service loop for the page's 0.5 MB module (0.3 s in the browser) */
    info.pt_serv_buf_size = 64 * 1024;
    info.user = s;
    s->ctx = lws_create_context(&info);
    if (!s->ctx) {
        r = pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0,
                        "cannot listen on %s:%d (in use? try --listen %s:PORT) or load the certificate %s", s->iface,
                        s->port, s->iface, s->cert);
        free(s);
        return r;
    }
    struct lws_vhost *vh = lws_get_vhost_by_name(s->ctx, "default");
    if (vh) {
        int p = lws_get_vhost_listen_port(vh);
        if (p > 0) s->port = p;
    }
    if (!new_token(s)) {
        pp_phone_server_destroy(s);
        return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "no random bytes for the pairing token");
    }
    if (!s->desc.quiet) {
        printf("phone: listening on https://%s:%d (certificate %s)\n", s->iface, s->port, s->cert);
        fflush(stdout);
    }
    *out = s;
    return PP_OK;
}

void pp_phone_server_destroy(pp_phone_server *s) {
    if (!s) return;
    if (s->ctx) lws_context_destroy(s->ctx);
    free(s->qr);
    free(s);
}

void pp_phone_server_service(pp_phone_server *s, int timeout_ms) {
    s->now = mono_now();
    /* lws 4: a negative timeout returns at once; >= 0 waits for the next event or timer */
    lws_service(s->ctx, timeout_ms <= 0 ? -1 : timeout_ms);
    s->now = mono_now();
}

bool pp_phone_server_step(pp_phone_server *s, double now, pp_phone_sample *out, pp_phone_hud *hud) {
    /* pings and arrivals are timed on the wall clock; `now` (the caller's step clock, close
     * to it) only says where the timeline is read */
    const double wall = mono_now();
    s->now = wall;
    const uint32_t n = s->desc.controllers;
    for (uint32_t i = 0; i < n; ++i) {
        slot *sl = &s->slots[i];
        if (sl->reserved && wall - sl->reserved_at > RESERVE_TIMEOUT_S) sl->reserved = false;
        if (!sl->connected) continue;
        if (wall >= sl->next_ping && !sl->want_ping) {
            if (pp_phone_link_ping(&sl->link, wall, sl->ping_msg, sizeof sl->ping_msg)) sl->want_ping = true;
            sl->pings_sent++;
            /* five quick pings for a first estimate, then every PING_PERIOD_S */
            sl->next_ping = wall + (sl->pings_sent < 5 ? 0.05 : PING_PERIOD_S);
            lws_callback_on_writable(sl->wsi);
        }
        if (wall >= sl->next_state) {
            sl->want_state = true;
            sl->next_state = wall + STATE_PERIOD_S;
            lws_callback_on_writable(sl->wsi);
        }
    }
    /* which slot drives */
    int active = s->active;
    bool keep = false;
    if (active >= 0 && active < (int)n && s->slots[active].link_live) {
        const pp_phone_link *l = &s->slots[active].link;
        keep = l->have_output && l->last_output.touch && s->slots[active].connected;
    }
    if (!keep) {
        /* a phone whose finger is down (and was lifted once since it came: not latched)
         * takes over; else the current one stays while it streams; else the latest */
        int touching = -1;
        for (uint32_t i = 0; i < n && touching < 0; ++i) {
            const slot *sl = &s->slots[i];
            const pp_phone_link *l = &sl->link;
            if (sl->link_live && sl->connected && l->pose_count && !l->latch &&
                l->poses[(l->pose_head + PP_PHONE_TIMELINE - 1) % PP_PHONE_TIMELINE].touch)
                touching = (int)i;
        }
        const bool streaming = active >= 0 && active < (int)n && s->slots[active].connected &&
                               s->slots[active].link_live && wall - s->slots[active].last_pose_at < PP_PHONE_SILENCE_S;
        if (touching >= 0) active = touching;
        else if (!streaming) {
            double best = -1.0;
            for (uint32_t i = 0; i < n; ++i) {
                const slot *sl = &s->slots[i];
                if (sl->link_live && sl->connected && sl->last_pose_at > best) {
                    best = sl->last_pose_at;
                    active = (int)i;
                }
            }
        }
    }
    s->active = active;
    pp_phone_hud h;
    memset(&h, 0, sizeof h);
    h.controllers = n;
    h.active_slot = -1;
    for (uint32_t i = 0; i < n; ++i) h.connected += s->slots[i].connected ? 1u : 0u;
    uint64_t drops = pp_phone_counters_drops(&s->counters.links);
    for (uint32_t i = 0; i < n; ++i)
        if (s->slots[i].link_live) drops += pp_phone_counters_drops(&s->slots[i].link.counters);
    h.drops = drops;
    bool have = false;
    /* every live link is sampled each step (its silence release is counted on time) */
    for (uint32_t i = 0; i < n; ++i) {
        slot *sl = &s->slots[i];
        if (!sl->link_live) continue;
        pp_phone_sample smp;
        pp_phone_info info;
        pp_phone_status st = pp_phone_link_sample(&sl->link, now, &smp, &info);
        sl->latency_s = st == PP_PHONE_STATUS_LIVE ? info.latency_s : 0.0;
        if ((int)i != active || st == PP_PHONE_STATUS_NONE) continue;
        *out = smp;
        have = true;
        h.active_slot = (int32_t)i;
        h.mode = sl->link.mode;
        h.status = st;
        h.rate_hz = sl->link.rate_hz;
        h.latency_ms = info.latency_s * 1e3;
        h.delay_ms = info.delay_s * 1e3;
        h.rtt_ms = sl->link.rtt_s * 1e3;
        h.jitter_ms = sl->link.jitter_s * 1e3;
        h.touch = smp.touch;
    }
    if (hud) *hud = h;
    return have;
}

void pp_phone_server_set_character(pp_phone_server *s, const char *state, bool held) {
    snprintf(s->state, sizeof s->state, "%s", state ? state : "-");
    for (char *c = s->state; *c; ++c)
        if (*c == ' ') *c = '_';
    s->held = held;
}

size_t pp_phone_hud_format(const pp_phone_hud *h, char *buf, size_t cap) {
    int n;
    if (h->active_slot < 0)
        n = snprintf(buf, cap, "phone: %u/%u connected, waiting for a pose (drops %llu)", h->connected, h->controllers,
                     (unsigned long long)h->drops);
    else
        n = snprintf(buf, cap, "phone %d (%u/%u) %s %s%.0f Hz, latency %.0f ms, rtt %.0f ms, jitter %.0f ms, drops %llu",
                     h->active_slot + 1, h->connected, h->controllers, pp_phone_mode_name(h->mode),
                     h->status == PP_PHONE_STATUS_RELEASED ? "released, " : h->touch ? "touch, " : "", h->rate_hz,
                     h->latency_ms, h->rtt_ms, h->jitter_ms, (unsigned long long)h->drops);
    if (n < 0) n = 0;
    return (size_t)n < cap ? (size_t)n : (cap ? cap - 1 : 0);
}

const char *pp_phone_server_url(const pp_phone_server *s) { return s->url; }

const uint8_t *pp_phone_server_qr(const pp_phone_server *s, uint32_t *out_width) {
    *out_width = s->qr_width;
    return s->qr;
}

uint16_t pp_phone_server_port(const pp_phone_server *s) { return (uint16_t)s->port; }

void pp_phone_server_get_counters(const pp_phone_server *s, pp_phone_server_counters *out) {
    *out = s->counters;
    for (uint32_t i = 0; i < s->desc.controllers; ++i)
        if (s->slots[i].link_live) pp_phone_counters_add(&out->links, &s->slots[i].link.counters);
}

size_t pp_phone_counters_json(const pp_phone_server_counters *c, char *buf, size_t cap) {
    size_t used = 0;
#define PUT(...)                                                                 \
    do {                                                                         \
        int k_ = snprintf(buf + used, used < cap ? cap - used : 0, __VA_ARGS__); \
        if (k_ > 0) used += (size_t)k_;                                          \
    } while (0)
    const pp_phone_counters *l = &c->links;
    PUT("{\"received\":%llu,\"poses\":%llu,\"pongs\":%llu,\"hellos\":%llu,\"drops\":{",
        (unsigned long long)l->received, (unsigned long long)l->poses, (unsigned long long)l->pongs,
        (unsigned long long)l->hellos);
    for (int i = 0; i < PP_PHONE_DROP_COUNT; ++i)
        PUT("%s\"%s\":%llu", i ? "," : "", pp_phone_drop_name((pp_phone_drop)i), (unsigned long long)l->drops[i]);
    PUT("},\"releases_silence\":%llu,\"releases_disconnect\":%llu,\"connects\":%llu,\"disconnects\":%llu,"
        "\"refused_token\":%llu,\"refused_busy\":%llu,\"refused_version\":%llu,\"pairings\":%llu}",
        (unsigned long long)l->releases_silence, (unsigned long long)l->releases_disconnect,
        (unsigned long long)c->connects, (unsigned long long)c->disconnects, (unsigned long long)c->refused_token,
        (unsigned long long)c->refused_busy, (unsigned long long)c->refused_version, (unsigned long long)c->pairings);
#undef PUT
    if (cap) buf[used < cap ? used : cap - 1] = '\0';
    return used;
}
