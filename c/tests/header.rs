//! The committed header is what cbindgen writes from src/lib.rs today: a stale header fails
//! here (run with `CRANEPLAN_BLESS=1` to rewrite it after changing the API).

use std::path::Path;

#[test]
fn the_committed_header_is_freshly_generated() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml"))
        .expect("c/cbindgen.toml reads");
    let mut fresh = Vec::new();
    cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut fresh);
    let fresh = String::from_utf8(fresh).expect("the header is UTF-8");
    let path = crate_dir.join("include/craneplan.h");
    if std::env::var_os("CRANEPLAN_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("the header writes");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "c/include/craneplan.h differs from what cbindgen generates from c/src/lib.rs; \
         regenerate it with CRANEPLAN_BLESS=1 cargo test -p craneplan-c --test header"
    );
    for function in [
        "craneplan_plan",
        "craneplan_problem_from_file",
        "craneplan_plan_free",
    ] {
        assert!(fresh.contains(function), "{function} is in the header");
    }
}
