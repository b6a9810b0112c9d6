/* A load case through the C ABI: Table 2, 3000 N, free rolling, the default load model (the
 * unilateral contact on the preset's tread layer; FLEXRING_LOAD_MODEL_DISTRIBUTED is the
 * paper's parabola), 30 modes. Prints the rim lowering and the strain at the patch centre,
 * samples one revolution of a strain gauge at 10 kHz and 60 km/h, and estimates the load
 * back from it.
 *
 * Build (from the repository root, after `cargo build --release -p flexring-capi`):
 *   cc -O2 -Icrates/flexring-capi/include examples/c/simulate.c \
 *      target/release/libflexring_capi.a -lm -lpthread -ldl -o target/simulate_c
 */
#include <stdio.h>
#include <stdlib.h>
#include "flexring.h"

static int check(FlexringStatus s, const char *what) {
    if (s != FLEXRING_STATUS_OK) {
        fprintf(stderr, "%s failed (%d): %s\n", what, (int)s, flexring_last_error_message());
        return 1;
    }
    return 0;
}

int main(void) {
    FlexringModel *model = NULL;
    if (check(flexring_model_new_preset("table2", 0.0, 30, 100, &model), "model")) return 1;

    FlexringLoadCase load = {.fz_n = 3000.0, .slip = 0.0, .load = FLEXRING_LOAD_MODEL_UNILATERAL, .patch_half_angle_rad = 0.0};
    FlexringSummary summary;
    if (check(flexring_solve(model, &load, &summary), "solve")) return 1;

    double phi = 0.0, w, v, strain;
    if (check(flexring_evaluate(model, &phi, 1, -0.005, &w, &v, &strain), "evaluate")) return 1;
    printf("rim_lowering_m=%.17g\n", summary.rim_lowering_m);
    printf("patch_half_angle_rad=%.17g\n", summary.patch_half_angle_rad);
    printf("strain_at_centre=%.17g\n", strain);

    /* A strain gauge at 10 kHz and 60 km/h: one revolution. */
    FlexringParams params;
    if (check(flexring_params_preset("table2", &params), "params")) return 1;
    FlexringModel *rolling = NULL;
    FlexringSensor *gauge = NULL;
    double speed_kmh = 60.0;
    if (check(flexring_model_new(&params, speed_kmh, 30, 100, &rolling), "rolling model")) return 1;
    if (check(flexring_sensor_new(FLEXRING_SENSOR_KIND_STRAIN, &params, speed_kmh, 30, 10000.0, 1.0,
                                  -3.141592653589793, -params.h / 2.0, 0, &gauge), "sensor")) return 1;
    size_t n = flexring_sensor_len(gauge);
    double *signal = malloc(n * sizeof(double));
    if (check(flexring_sensor_sample(gauge, rolling, &load, signal, NULL, n, NULL), "sample")) return 1;
    double peak = signal[0];
    for (size_t i = 1; i < n; i++) if (signal[i] > peak) peak = signal[i];
    printf("samples=%zu peak_strain=%.6g\n", n, peak);

    /* Estimate the load back from that revolution (the signal came from 30 modes). */
    FlexringEstimator *est = NULL;
    if (check(flexring_estimator_new(&params, FLEXRING_SENSOR_KIND_STRAIN, 30, 30, &est), "estimator")) return 1;
    FlexringEstimate e;
    size_t per_rev = (size_t)(10000.0 * 2.0 * 3.141592653589793 * params.radius / (speed_kmh / 3.6) + 0.5);
    if (check(flexring_estimate(est, signal, per_rev < n ? per_rev : n, 10000.0, speed_kmh, &e), "estimate")) return 1;
    printf("estimated_fz_n=%.3f fz_se_n=%.3g flags=%u stop_reason=%s\n", e.fz_n, e.fz_se_n, e.flags,
           flexring_stop_reason_name(e.stop_reason));
    flexring_estimator_free(est);

    /* Errors come back as statuses with a message, never a crash. */
    FlexringLoadCase bad = load;
    bad.fz_n = -1.0;
    FlexringStatus s = flexring_solve(model, &bad, NULL);
    printf("bad load: status %d: %s\n", (int)s, flexring_last_error_message());

    free(signal);
    flexring_sensor_free(gauge);
    flexring_model_free(rolling);
    flexring_model_free(model);
    return s == FLEXRING_STATUS_INVALID_ARGUMENT ? 0 : 1;
}
