//! A serial chain URDF of any length, for the tests and the cost-per-period example.

/// A serial chain of `n` links, each 0.3 m along its z, joints alternating about z and y (the
/// first about y, so that gravity acts on it). Masses 2.0, 1.8, ... kg, COM mid-link.
pub fn chain_urdf(n: usize) -> String {
    let mut links = String::from("<link name=\"base\"/>\n");
    let mut joints = String::new();
    for i in 0..n {
        let mass = 2.0 - 0.2 * i as f64;
        let (ixx, izz) = (mass * 0.3 * 0.3 / 12.0, 0.002);
        links.push_str(&format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0 0 0.15\"/><mass value=\"{mass}\"/>\
             <inertia ixx=\"{ixx}\" iyy=\"{ixx}\" izz=\"{izz}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>\
             </inertial></link>\n"
        ));
        let parent = if i == 0 {
            "base".to_owned()
        } else {
            format!("l{}", i - 1)
        };
        let z = if i == 0 { 0.0 } else { 0.3 };
        let axis = if i % 2 == 0 { "0 1 0" } else { "0 0 1" };
        joints.push_str(&format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"{parent}\"/>\
             <child link=\"l{i}\"/><origin xyz=\"0 0 {z}\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"5\"/></joint>\n"
        ));
    }
    format!("<?xml version=\"1.0\"?>\n<robot name=\"chain{n}\">\n{links}{joints}</robot>\n")
}
