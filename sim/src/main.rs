//! The `walker` command: see `walker --help`.
fn main() -> std::process::ExitCode {
    walker_sim::cli::main()
}
