fn main() -> std::process::ExitCode {
    armsim::cli::main()
}
