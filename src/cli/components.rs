use crate::config::BUILTINS;
use clap::Args;

#[derive(Debug, Args)]
pub struct ComponentsArgs {
    /// Only this kind (bearing, vehicle, track).
    #[arg(long)]
    pub kind: Option<String>,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
}

#[derive(serde::Serialize)]
struct Row {
    kind: &'static str,
    name: &'static str,
    path: &'static str,
    description: String,
}

/// The `description` field of a component file, read without full parsing.
fn description(text: &str) -> String {
    serde_yaml::from_str::<serde_yaml::Value>(text)
        .ok()
        .and_then(|v| {
            v.get("description")
                .and_then(|d| d.as_str())
                .map(str::to_string)
        })
        .unwrap_or_default()
        .trim()
        .to_string()
}

pub fn run(a: ComponentsArgs) -> crate::Result<u8> {
    if let Some(k) = &a.kind {
        let kinds: Vec<&str> = {
            let mut v: Vec<&str> = BUILTINS.iter().map(|b| b.kind).collect();
            v.dedup();
            v
        };
        if !kinds.contains(&k.as_str()) {
            return Err(crate::InputError::new(format!(
                "unknown kind; known: {}",
                kinds.join(", ")
            ))
            .field("--kind")
            .value(k)
            .into());
        }
    }
    let rows: Vec<Row> = BUILTINS
        .iter()
        .filter(|b| a.kind.as_deref().is_none_or(|k| k == b.kind))
        .map(|b| Row {
            kind: b.kind,
            name: b.name,
            path: b.path,
            description: description(b.text),
        })
        .collect();
    super::output_format::emit(a.output.get(), "Built-in components", &rows, || {
        println!("{:<8} {:<22} DESCRIPTION", "KIND", "NAME");
        for r in &rows {
            println!("{:<8} {:<22} {}", r.kind, r.name, r.description);
        }
    })?;
    Ok(super::EXIT_OK)
}
