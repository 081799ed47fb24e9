/* A minimal lock-step client in C: positional correction over `rig serve` (docs/lockstep.md).
 *
 *     cc -O2 -o lockstep_client examples/lockstep_client.c
 *     rig serve --mode positional --listen 127.0.0.1:5555 &
 *     ./lockstep_client 127.0.0.1 5555
 *
 * Reads the rig's hello (eps and H), answers every observation with M = -eps*H*s on the outer
 * axis, and at the end prints the summary JSON the rig sends and exits with the rig's exit code.
 * Frames are little-endian (as on x86-64 and AArch64, where this example runs): u32 length of
 * the rest, u16 version, u16 kind, payload. Only POSIX sockets; no JSON parser needed. */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

enum { VERSION = 3, HELLO = 1, CLIENT_HELLO = 2, OBSERVATION = 3, TORQUES = 4, END = 5 };

static int read_all(int fd, void *buf, size_t n) {
    char *p = buf;
    while (n > 0) {
        ssize_t k = read(fd, p, n);
        if (k <= 0) return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

static int write_all(int fd, const void *buf, size_t n) {
    const char *p = buf;
    while (n > 0) {
        ssize_t k = write(fd, p, n);
        if (k <= 0) return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

/* One frame: its kind, and the payload in *payload (malloc'd, NUL-terminated), its size in *n. */
static int read_frame(int fd, uint16_t *kind, char **payload, uint32_t *n) {
    unsigned char h[8];
    if (read_all(fd, h, 8) != 0) return -1;
    uint32_t len;
    uint16_t version;
    memcpy(&len, h, 4);
    memcpy(&version, h + 4, 2);
    memcpy(kind, h + 6, 2);
    if (version != VERSION || len < 4 || len > (1u << 20)) return -1;
    *n = len - 4;
    *payload = malloc(*n + 1);
    if (*payload == NULL || read_all(fd, *payload, *n) != 0) return -1;
    (*payload)[*n] = 0;
    return 0;
}

static int send_frame(int fd, uint16_t kind, const void *payload, uint32_t n) {
    unsigned char h[8];
    uint32_t len = n + 4;
    uint16_t version = VERSION;
    memcpy(h, &len, 4);
    memcpy(h + 4, &version, 2);
    memcpy(h + 6, &kind, 2);
    return write_all(fd, h, 8) || write_all(fd, payload, n);
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s HOST PORT\n", argv[0]);
        return 2;
    }
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    struct sockaddr_in a = {0};
    a.sin_family = AF_INET;
    a.sin_port = htons((uint16_t)atoi(argv[2]));
    if (fd < 0 || inet_pton(AF_INET, argv[1], &a.sin_addr) != 1 || connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        perror("connect");
        return 1;
    }
    int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);

    uint16_t kind;
    char *p;
    uint32_t n;
    if (read_frame(fd, &kind, &p, &n) != 0 || kind != HELLO || n < 56) {
        fprintf(stderr, "lockstep_client: no hello from the rig\n");
        return 1;
    }
    double fixed[7]; /* timestep, control period, duration, H, eps, ki/H, max torque */
    memcpy(fixed, p, sizeof fixed);
    free(p);
    double k = fixed[4] * fixed[3]; /* eps*H, as the rig's own law */
    const char *name = "examples/lockstep_client.c";
    if (send_frame(fd, CLIENT_HELLO, name, (uint32_t)strlen(name)) != 0) return 1;

    long answers = 0;
    for (;;) {
        if (read_frame(fd, &kind, &p, &n) != 0) {
            fprintf(stderr, "lockstep_client: the rig closed the connection\n");
            return 1;
        }
        if (kind == OBSERVATION && n == 16 + 35 * 8) {
            uint64_t sample;
            double reading;
            memcpy(&sample, p + 8, 8);
            memcpy(&reading, p + 16 + 2 * 8, 8); /* after step, sample, t, dt */
            unsigned char t[24];
            double outer = -(k * reading), inner = 0.0;
            memcpy(t, &sample, 8);
            memcpy(t + 8, &outer, 8);
            memcpy(t + 16, &inner, 8);
            free(p);
            if (send_frame(fd, TORQUES, t, sizeof t) != 0) return 1;
            answers++;
        } else if (kind == END && n >= 4) {
            uint32_t status;
            memcpy(&status, p, 4);
            printf("%s\n", p + 4);
            fprintf(stderr, "lockstep_client: %ld answers, rig exit code %u\n", answers, status);
            free(p);
            close(fd);
            return (int)status;
        } else {
            fprintf(stderr, "lockstep_client: unexpected frame kind %u\n", kind);
            return 1;
        }
    }
}
