//! User-defined Bernstein-type operators through the open design (issue 18): the
//! Bernstein–Durrmeyer, genuine Bernstein–Durrmeyer and α-Bernstein–Durrmeyer operators of
//! `user_ops`, each with every generic check. Run: `cargo run -p bks-operators --example durrmeyer`.

mod user_ops;

fn main() -> Result<(), bks_operators::Error> {
    print!("{}", user_ops::run()?);
    Ok(())
}
