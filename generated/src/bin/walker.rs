//! The `walker` command over the models of this workspace: see `walker --help`.
fn main() -> std::process::ExitCode {
    walker_sim::cli::main(walker_generated::MODELS)
}
