//! The `walker` command over the models of this workspace: see `walker --help`.
fn main() -> std::process::ExitCode {
    walker_cli::cli::main(walker_generated::MODELS)
}
