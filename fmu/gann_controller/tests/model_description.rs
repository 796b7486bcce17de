//! The committed modeldescription/GannController.xml,
//! modeldescription/fmi3/GannController.xml and the parameters' paper symbols
//! modeldescription/GannController.symbols are the ones the declaration
//! generates. `UPDATE_MODEL_DESCRIPTION=1 cargo test -p gann_controller`
//! rewrites them.

use GannController::GannController as Controller;

#[test]
fn model_descriptions_are_current() {
    fmi_layer::validate_variables::<Controller>().unwrap();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription");
    fmi_layer::check_reviewed_copies::<Controller>(dir.as_ref()).unwrap();
}

#[test]
fn parameter_symbols_are_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription/GannController.symbols");
    let symbols = paramtable::symbols(gann::PARAMS);
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some_and(|v| v == "1") {
        std::fs::write(path, &symbols).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed == symbols,
        "stale: {path}; rewrite with `UPDATE_MODEL_DESCRIPTION=1 cargo test -p gann_controller`"
    );
}
