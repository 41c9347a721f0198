//! Prints a seeded random stable stack as scene TOML ([`aerie::assembly::generate::random_stack`]):
//! boxes in separate columns on a grid, the scenes `scripts/assembly-scaling` plans. A bench
//! target without a harness, not an example: `cargo test` builds every example (one more
//! binary linking the physics engine), and only `cargo bench` builds this.
//!
//! ```sh
//! cargo bench -q --bench random_stack -- 1 2000 > /tmp/stack2000.toml
//! aerie assemble /tmp/stack2000.toml -o /tmp/stack2000.xml
//! ```
//!
//! `cargo bench` passes `--bench` to every bench target: alone (a plain `cargo bench`), it
//! prints nothing and exits 0.

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    if args.is_empty() && std::env::args().any(|a| a == "--bench") {
        return;
    }
    let parse = |i: usize| args.get(i).and_then(|a| a.parse::<u64>().ok());
    let (Some(seed), Some(parts), 2) = (parse(0), parse(1), args.len()) else {
        eprintln!("usage: cargo bench -q --bench random_stack -- SEED PARTS");
        std::process::exit(2);
    };
    print!(
        "{}",
        aerie::assembly::generate::random_stack(seed, parts as usize)
    );
}
