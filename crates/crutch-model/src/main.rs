//! The `crutch-model` command line: predicts a swing-through crutch gait
//! cycle (see `crutch-model --help` and the crate README).

fn main() -> std::process::ExitCode {
    crutch_model::app::main()
}
