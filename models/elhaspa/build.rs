fn main() {
    // Never unload this library on Linux: Rust's thread-local destructors in
    // an unloaded cdylib crash the host at thread exit (DESIGN.md §3), and
    // masters such as libcosim dlopen/dlclose once per instance. (`-z` is an
    // ELF linker option; Windows DLLs need nothing of the kind.)
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
    // Reproducible DLLs: no link time in the PE header.
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("windows") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--no-insert-timestamp");
    }
}
