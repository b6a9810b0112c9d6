use flexring::reference::ReferenceCase;
fn main() {
    let mut c = ReferenceCase::new().unwrap();
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(10000);
    for _ in 0..n {
        c.run_fast().unwrap();
    }
    println!("{}", c.strain[180]);
}
