pub fn savings(inst: &crate::model::Instance) -> crate::plan::Plan {
    let _ = inst;
    todo!()
}
