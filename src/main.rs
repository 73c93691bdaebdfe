//! The `workcell` binary: everything lives in the library.

fn main() -> std::process::ExitCode {
    workcell::cli::main()
}
