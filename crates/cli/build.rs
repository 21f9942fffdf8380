//! The CLI build's identity: an FNV-1a digest of its own sources (`src/`), which sweep
//! files name in their `# build:` line beside the core's, so that sweep shards computed by
//! two different builds are not merged as one. The digest is the core's own
//! (`crates/core/build/source_digest.rs`), of this crate's files.

include!("../core/build/source_digest.rs");

fn main() {
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=../core/build/source_digest.rs");
    let h = source_digest(Path::new(env!("CARGO_MANIFEST_DIR")));
    println!("cargo:rustc-env=ROTORPATH_CLI_SOURCE={h:016x}");
}
