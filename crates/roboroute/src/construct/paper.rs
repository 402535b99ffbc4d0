pub fn paper(inst: &crate::model::Instance) -> crate::plan::Plan {
    let _ = inst;
    todo!()
}
