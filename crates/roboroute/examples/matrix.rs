//! Builds the distance matrix of a JSON mission (on a map or a network) and says how long it
//! took, for measuring time and memory from outside (`/usr/bin/time -v`):
//! `cargo run --release -p roboroute --example matrix -- MISSION.json`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: matrix MISSION.json")?;
    let t = std::time::Instant::now();
    let inst = roboroute::formats::load(std::path::Path::new(&path), &Default::default())?;
    let nodes = inst.network.as_ref().map_or(0, |e| e.network.len());
    println!(
        "{}: {} sites on {} network nodes, matrix in {:.3} s (load included)",
        inst.name,
        inst.n_sites(),
        nodes,
        t.elapsed().as_secs_f64()
    );
    Ok(())
}
