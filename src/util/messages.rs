//! The one place library code talks to the user while it works: notes ("skipping the upstream
//! IKNet", "training 3 zoo members") go to stderr, which keeps stdout for a command's result. An
//! embedding program (or a test) can capture them instead with [`set_sink`].
use std::sync::RwLock;

type Sink = Box<dyn Fn(&str) + Send + Sync>;

static SINK: RwLock<Option<Sink>> = RwLock::new(None);

/// Reports `message` (one line, no trailing newline) to the user.
pub fn note(message: &str) {
    match SINK.read().ok().as_deref() {
        Some(Some(sink)) => sink(message),
        _ => eprintln!("{message}"),
    }
}

/// Sends every later note to `sink` (`None`: back to stderr).
pub fn set_sink(sink: Option<Sink>) {
    if let Ok(mut s) = SINK.write() {
        *s = sink;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    #[test]
    fn notes_reach_the_sink() {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let s = seen.clone();
        set_sink(Some(Box::new(move |m| {
            s.lock().unwrap().push(m.to_string())
        })));
        note("one");
        note("two");
        set_sink(None);
        assert_eq!(*seen.lock().unwrap(), ["one", "two"]);
    }
}
