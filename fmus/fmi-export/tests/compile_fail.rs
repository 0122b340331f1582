//! Declaration mistakes that `#[derive(FmuVariables)]` rejects at compile time, each with a
//! message naming the offending token (expected messages in `tests/ui/*.stderr`).

#[test]
fn declaration_errors_are_compile_errors() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
