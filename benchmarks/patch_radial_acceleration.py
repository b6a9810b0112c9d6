"""What is left of the radial accelerometer reading at the patch centre, unilateral contact.

For each preset and load at 60 km/h (converged modes, the preset's tread k_t): the reading
a_r at φ = 0 in units of its free level Ω²(R + y), from `flexring signal --sensor accel`
at 200 kHz, against the curvature of the tread's compression, −(∂²q/∂φ²)/(R k_t), with q
the road's pressure of `flexring simulate --load unilateral` on 36 000 points (a parabola
fitted by least squares over the central 60 % of the patch); and the mean of a_r over the
central half of the patch (the quantity of the 15 % check):

    python3 benchmarks/patch_radial_acceleration.py [path/to/flexring]

Plain Python, no numpy.
"""

import json
import subprocess
import sys

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/flexring"


def run(args):
    out = subprocess.run([BIN, *args, "--format", "json"], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out)


def parabola_curvature(xs, ys):
    """2·c2 of the least-squares fit y = c0 + c1 x + c2 x² (normal equations, Cramer)."""
    s = [sum(x**k for x in xs) for k in range(5)]
    t = [sum(y * x**k for x, y in zip(xs, ys)) for k in range(3)]
    a = [[s[0], s[1], s[2]], [s[1], s[2], s[3]], [s[2], s[3], s[4]]]

    def det(m):
        return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))

    m = [row[:2] + [t[r]] for r, row in enumerate(a)]
    return 2.0 * det(m) / det(a)


print("| preset | Fz [N] | contact length [mm] | a_r(0) / free | −q''/(R k_t) | mean a_r, central half / free |")
print("|---|---|---|---|---|---|")
for preset in ["table2", "int1", "int2"]:
    for fz in [1000, 3000, 5000]:
        common = ["--preset", preset, "--fz-n", str(fz), "--load", "unilateral"]
        sim = run(["simulate", *common, "--points", "36000"])
        s = sim["summary"]
        radius, k_t = s["params"]["radius"], s["params"]["k_t"]
        half = 0.5 * (s["patch_trail_rad"] - s["patch_lead_rad"])
        centre = [(p, q) for p, q in zip(sim["phi_rad"], sim["pressure_n_per_m"])
                  if abs(p) <= 0.3 * half]
        curvature = parabola_curvature([p for p, _ in centre], [q for _, q in centre])
        predicted = -curvature / (radius * k_t)
        sig = run(["signal", "--sensor", "accel", *common, "--speed-kmh", "60",
                   "--sample-rate-hz", "200000"])
        omega = 60 / 3.6 / radius
        free = omega**2 * (radius + sig["summary"]["sensor_offset_m"])
        phi, a_r = sig["phi_rad"], sig["a_r_mps2"]
        at_centre = min(range(len(phi)), key=lambda j: abs(phi[j]))
        lead, trail = sig["summary"]["patch_lead_rad"], sig["summary"]["patch_trail_rad"]
        inside = [a for a, p in zip(a_r, phi) if 0.5 * lead < p < 0.5 * trail]
        print(f"| {preset} | {fz} | {1e3 * s['contact_length_m']:.1f} | "
              f"{a_r[at_centre] / free:.3f} | {predicted:.3f} | "
              f"{sum(inside) / len(inside) / free:.3f} |")
