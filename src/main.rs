//! The `cognicell` binary: everything is in the library's `cli` module.

/// mimalloc instead of the system allocator: the kernel and the RETE make and free many
/// small objects per decision (tokens, preferences, instantiations), and the rule loader
/// frees millions of AST nodes at once; glibc's malloc was a sixth of a decision's time.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    cognicell::cli::main()
}
