use realfft::RealFftPlanner;
use rustfft::num_complex::Complex64;
use std::time::Instant;
fn main() {
    for n in [360usize, 72] {
        let mut planner = RealFftPlanner::<f64>::new();
        let c2r = planner.plan_fft_inverse(n);
        let mut input = c2r.make_input_vec();
        let mut output = c2r.make_output_vec();
        let mut scratch = c2r.make_scratch_vec();
        let it = 200_000;
        let t = Instant::now();
        for _ in 0..it {
            input.fill(Complex64::new(0.0, 0.0));
            input[3] = Complex64::new(1.0, 0.5);
            c2r.process_with_scratch(&mut input, &mut output, &mut scratch).unwrap();
        }
        println!("c2r n={n} {:.0} ns  {:?}", t.elapsed().as_nanos() as f64 / it as f64, output[1]);
        let fft = rustfft::FftPlanner::<f64>::new().plan_fft_inverse(n);
        let mut buf = vec![Complex64::new(0.0, 0.0); n];
        let mut scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        let t = Instant::now();
        for _ in 0..it { buf.fill(Complex64::new(0.0, 0.0)); buf[3] = Complex64::new(1.0, 0.5); fft.process_with_scratch(&mut buf, &mut scratch); }
        println!("c2c n={n} {:.0} ns  {:?}", t.elapsed().as_nanos() as f64 / it as f64, buf[1]);
    }
}
