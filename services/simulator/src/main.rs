//! `simulator`: the built-in simulator on its own, e.g. as the field for another stack.
//! `supervisor run` starts the same code as `supervisor stage simulator`.

fn main() -> std::process::ExitCode {
    simulator::process::main(std::env::args().skip(1).collect())
}
