pub fn ballou() {}
pub fn ballou_reference() {}
