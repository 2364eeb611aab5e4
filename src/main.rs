//! The `cognicell` binary: everything is in the library's `cli` module.
fn main() -> std::process::ExitCode {
    cognicell::cli::main()
}
