//! The angles of a strain curve's tensile peak near φ = 0 and of its compressive peaks on
//! either side, each refined by the vertex of the parabola through its neighbours. Shared by
//! the convergence test and the `convergence` example.

use flexring::Curves;

pub fn peaks(c: &Curves) -> [f64; 3] {
    let step = c.phi[1] - c.phi[0];
    let find = |lo: f64, hi: f64, sign: f64| {
        let j = (1..c.phi.len() - 1)
            .filter(|&j| c.phi[j] > lo && c.phi[j] < hi)
            .max_by(|&a, &b| (sign * c.strain[a]).total_cmp(&(sign * c.strain[b])))
            .expect("a peak inside the window");
        let (ym, y0, yp) = (c.strain[j - 1], c.strain[j], c.strain[j + 1]);
        let den = ym - 2.0 * y0 + yp;
        let off = if den != 0.0 {
            (0.5 * (ym - yp) / den).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        c.phi[j] + off * step
    };
    let centre = find(-0.2, 0.2, 1.0);
    [find(-1.2, centre, -1.0), centre, find(centre, 1.2, -1.0)]
}
