//! Prints the generated arm module and its report (for a quick look; build.rs is the real user).
fn main() {
    let t = std::time::Instant::now();
    let e = tvsmc_codegen::targets::arm();
    eprintln!("traced + emitted in {:?}", t.elapsed());
    println!("{}", e.report);
    println!("{}", e.code);
}
