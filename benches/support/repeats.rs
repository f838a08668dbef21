//! The measure of Pinocchio's harness (`benches/pinocchio/bench.cpp`), shared by the benches that print a table
//! beside it.

/// Pinocchio's harness's measure (`benches/pinocchio/bench.cpp`): repeats of a loop over the states, each about
/// 10 ms long, giving the median and the fastest repeat in ns per call, printed as one table beside criterion's.
pub(crate) fn repeats(name: &str, function: &str, calls_per_pass: usize, mut pass: impl FnMut()) {
    const REPEATS: usize = 31;
    let start = std::time::Instant::now();
    let mut passes = 0usize;
    while start.elapsed().as_secs_f64() < 0.01 {
        pass();
        passes += 1;
    }
    let mut times: Vec<f64> = (0..REPEATS)
        .map(|_| {
            let t = std::time::Instant::now();
            for _ in 0..passes {
                pass();
            }
            t.elapsed().as_secs_f64() * 1e9 / (passes * calls_per_pass) as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    println!("{name:<8} {function:<18} {:>10.1} {:>10.1}", times[REPEATS / 2], times[0]);
}
