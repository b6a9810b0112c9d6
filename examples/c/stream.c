/* The streaming estimator through the C ABI: reads a strain record made by `flexring signal`
 * (a CSV with `t_s` and `strain` columns, `#` lines skipped) from the file given, pushes its
 * samples in chunks of 500, and prints one line per revolution: rev, t_s, fz_n, fx_n, flags.
 * The test suite checks these against `flexring estimate --format json` on the same file.
 *
 * Build (from the repository root, after `cargo build --release -p flexring-capi`):
 *   cc -O2 -Icrates/flexring-capi/include examples/c/stream.c \
 *      target/release/libflexring_capi.a -lm -lpthread -ldl -o target/stream_c
 * Run: target/stream_c record.csv PRESET SAMPLE_RATE_HZ
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "flexring.h"

static int check(FlexringStatus s, const char *what) {
    if (s != FLEXRING_STATUS_OK) {
        fprintf(stderr, "%s failed (%d): %s\n", what, (int)s, flexring_last_error_message());
        return 1;
    }
    return 0;
}

static void print(const FlexringRevolution *r, size_t n) {
    for (size_t i = 0; i < n; i++) {
        if (r[i].status != FLEXRING_STATUS_OK) {
            printf("rev=%llu t_s=%.17g error\n", (unsigned long long)r[i].rev, r[i].t_s);
            continue;
        }
        printf("rev=%llu t_s=%.17g fz_n=%.17g fx_n=%.17g flags=%u\n", (unsigned long long)r[i].rev,
               r[i].t_s, r[i].estimate.fz_n, r[i].estimate.fx_n, r[i].estimate.flags);
    }
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s record.csv PRESET SAMPLE_RATE_HZ\n", argv[0]);
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    FlexringParams params;
    if (check(flexring_params_preset(argv[2], &params), "params")) return 1;
    FlexringStream *stream = NULL;
    if (check(flexring_stream_new(&params, FLEXRING_SENSOR_KIND_STRAIN, atof(argv[3]), 0.0, 30, 0, 0, 0.0,
                                  0.0, &stream), "stream")) return 1;
    char line[4096];
    int column = -1;
    double chunk[500];
    size_t filled = 0, written = 0;
    FlexringRevolution revs[8];
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == '\n') continue;
        if (column < 0) {
            /* The header: find the strain column. */
            int c = 0;
            for (char *tok = strtok(line, ",\r\n"); tok; tok = strtok(NULL, ",\r\n"), c++)
                if (strcmp(tok, "strain") == 0) column = c;
            if (column < 0) {
                fprintf(stderr, "no strain column\n");
                return 1;
            }
            continue;
        }
        int c = 0;
        for (char *tok = strtok(line, ",\r\n"); tok; tok = strtok(NULL, ",\r\n"), c++)
            if (c == column) chunk[filled++] = atof(tok);
        if (filled == 500) {
            if (check(flexring_stream_push(stream, chunk, filled, revs, 8, &written), "push")) return 1;
            print(revs, written);
            filled = 0;
        }
    }
    fclose(f);
    if (check(flexring_stream_push(stream, chunk, filled, revs, 8, &written), "push")) return 1;
    print(revs, written);
    do {
        if (check(flexring_stream_finish(stream, revs, 8, &written), "finish")) return 1;
        print(revs, written);
    } while (written == 8);
    flexring_stream_free(stream);
    return 0;
}
