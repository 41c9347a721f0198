//! Prints a seeded random stable stack as scene TOML ([`aerie::assembly::generate::random_stack`]):
//! boxes in separate columns on a grid, for measuring the assembly planner on large scenes.
//!
//! ```sh
//! cargo run --release --example random_stack -- 1 2000 > /tmp/stack2000.toml
//! aerie assemble /tmp/stack2000.toml -o /tmp/stack2000.xml
//! ```

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let parse = |i: usize| args.get(i).and_then(|a| a.parse::<u64>().ok());
    let (Some(seed), Some(parts), 2) = (parse(0), parse(1), args.len()) else {
        eprintln!("usage: random_stack SEED PARTS");
        std::process::exit(2);
    };
    print!(
        "{}",
        aerie::assembly::generate::random_stack(seed, parts as usize)
    );
}
