use nanoswim::model::chart::so3_right_jacobian_inv;
use nalgebra::Vector3;
use num_dual::Dual64;
fn main() {
    for &t in &[0.0099f64, 0.01001, 0.02, 0.1] {
        let u = Vector3::new(Dual64::new(0.0,0.0), Dual64::new(0.0,0.0), Dual64::new(t,1.0));
        let u2 = Vector3::new(Dual64::new(0.0,0.0), Dual64::new(0.0,0.0), Dual64::new(t,1.0));
        let j = so3_right_jacobian_inv(&u);
        // compare with u rotated
        let v = Vector3::new(Dual64::new(t*0.6,0.6), Dual64::new(t*0.8,0.8), Dual64::new(0.0,0.0));
        let jv = so3_right_jacobian_inv(&v);
        let _ = u2;
        println!("t={t} j00={} d={} | jv(0,1) {} d {}", j[(0,0)].re, j[(0,0)].eps, jv[(0,1)].re, jv[(0,1)].eps);
    }
}
