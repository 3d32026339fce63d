//! The `hand-render` executable; everything it does lives in the library of the same name.

fn main() -> std::process::ExitCode {
    hand_render::main()
}
