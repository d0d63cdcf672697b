fn main() {
    // Never unload this library: Rust's thread-local destructors in an
    // unloaded cdylib crash the host at thread exit (DESIGN.md §3), and masters
    // such as libcosim dlopen/dlclose once per instance.
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
}
