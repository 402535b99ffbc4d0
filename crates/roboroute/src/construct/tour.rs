pub fn improve_tour() {}
