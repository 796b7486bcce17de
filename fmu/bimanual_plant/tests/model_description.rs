//! The committed modelDescription.xml is the one the binary's variable table
//! generates. `UPDATE_MODEL_DESCRIPTION=1 cargo test` rewrites it.

use BimanualPlant::BimanualPlant as Plant;

#[test]
fn model_description_is_current() {
    fmi2::validate_variables::<Plant>().unwrap();
    let xml = fmi2::model_description::<Plant>();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription/BimanualPlant.xml");
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        std::fs::write(path, &xml).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(committed == xml, "{path} is stale: run `UPDATE_MODEL_DESCRIPTION=1 cargo test -p bimanual_plant`");
}
