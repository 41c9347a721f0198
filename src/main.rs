mod cli;

// The allocator (mimalloc, its arena reservation set before the first allocation):
// `cli/allocator.rs`.

fn main() -> std::process::ExitCode {
    cli::main()
}
