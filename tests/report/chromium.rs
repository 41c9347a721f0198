//! A small driver of a real Chromium for the browser test, over the DevTools protocol on a pipe
//! (`--remote-debugging-pipe`: Chromium reads commands from its fd 3 and writes replies and
//! events to its fd 4, each a JSON message ended by a NUL byte). No websocket, no port, no TLS:
//! what it needs beyond the standard library is serde_json, libc (to hand Chromium the two
//! pipe ends as fds 3 and 4) and base64 (screenshots come back base64-encoded).
//!
//! Every wait has a deadline: a Chromium that hangs or dies fails the test with what it was
//! waiting for and where its own log is, never hangs it.

use base64::Engine;
use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Write};
use std::os::fd::{AsRawFd, RawFd};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

/// How long one reply or event may take (Chromium starts slowly on a loaded machine).
const PATIENCE: Duration = Duration::from_secs(60);

/// The switches headless automation wants: nothing in the background (no network of its own,
/// no throttled timers: the test plays the replay in real time), a fixed colour profile.
const SWITCHES: [&str; 20] = [
    "--headless",
    "--no-sandbox",
    "--remote-debugging-pipe",
    "--disable-gpu",
    "--disable-quic",
    "--disable-component-update",
    "--disable-background-networking",
    "--disable-background-timer-throttling",
    "--disable-backgrounding-occluded-windows",
    "--disable-renderer-backgrounding",
    "--disable-breakpad",
    "--disable-default-apps",
    "--disable-dev-shm-usage",
    "--disable-extensions",
    "--disable-sync",
    "--force-color-profile=srgb",
    "--no-first-run",
    "--password-store=basic",
    "--use-mock-keychain",
    "--enable-automation",
];

/// One Chromium with one page, attached to that page's session.
pub struct Chromium {
    child: Child,
    commands: std::io::PipeWriter,
    messages: Receiver<Result<Value, String>>,
    next_id: u64,
    session: String,
    /// Every event received so far, in order (`{"method", "params", "sessionId"}`).
    pub events: Vec<Value>,
    log: PathBuf,
    _profile: tempfile::TempDir,
}

impl Chromium {
    /// Starts the browser at `path` with a fresh profile and a `width` x `height` window, its
    /// own output in `log`, and opens one blank page with the Page, Runtime, Network and Log
    /// domains enabled (their events are collected in `events`).
    pub fn launch(path: &Path, (width, height): (u32, u32), log: &Path) -> Chromium {
        let profile = tempfile::tempdir().unwrap();
        let (their_commands, commands) = std::io::pipe().unwrap();
        let (replies, their_replies) = std::io::pipe().unwrap();
        let (from, to) = (their_commands.as_raw_fd(), their_replies.as_raw_fd());
        let output = std::fs::File::create(log).unwrap();
        let mut command = Command::new(path);
        command
            .args(SWITCHES)
            .arg(format!("--window-size={width},{height}"))
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(output.try_clone().unwrap())
            .stderr(output);
        // SAFETY: between fork and exec the closure calls only fcntl, dup2 and close, which
        // are async-signal-safe, on descriptors this process owns until `spawn` returns. The
        // two pipe ends are first copied above fd 10, so neither is 3 or 4 when dup2 puts them
        // there (dup2 onto itself would keep close-on-exec set, and one could overwrite the
        // other); dup2's copies are inherited across exec, the pipes' own fds are not.
        unsafe {
            command.pre_exec(move || {
                let high = |fd: RawFd| match libc::fcntl(fd, libc::F_DUPFD, 10) {
                    -1 => Err(std::io::Error::last_os_error()),
                    fd => Ok(fd),
                };
                let (from, to) = (high(from)?, high(to)?);
                for (fd, target) in [(from, 3), (to, 4)] {
                    if libc::dup2(fd, target) == -1 {
                        return Err(std::io::Error::last_os_error());
                    }
                    libc::close(fd);
                }
                Ok(())
            });
        }
        let child = command
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", path.display()));
        // The child has its copies; closing ours lets each side see the other's end of file.
        drop((their_commands, their_replies));
        let (send, messages) = channel();
        std::thread::spawn(move || {
            let mut replies = BufReader::new(replies);
            loop {
                let mut message = Vec::new();
                let (read, end) = match replies.read_until(0, &mut message) {
                    Ok(0) => (Err("Chromium closed its end of the pipe".into()), true),
                    Ok(_) => (
                        serde_json::from_slice(message.strip_suffix(b"\0").unwrap_or(&message))
                            .map_err(|e| format!("a message that is not JSON: {e}")),
                        false,
                    ),
                    Err(e) => (Err(format!("reading the pipe: {e}")), true),
                };
                if send.send(read).is_err() || end {
                    return;
                }
            }
        });
        let mut browser = Chromium {
            child,
            commands,
            messages,
            next_id: 0,
            session: String::new(),
            events: Vec::new(),
            log: log.to_path_buf(),
            _profile: profile,
        };
        let target = browser.send(None, "Target.createTarget", json!({"url": "about:blank"}));
        let target = target["targetId"].clone();
        let attached = browser.send(
            None,
            "Target.attachToTarget",
            json!({"targetId": target, "flatten": true}),
        );
        browser.session = attached["sessionId"].as_str().unwrap().to_string();
        for domain in ["Page", "Runtime", "Network", "Log"] {
            browser.call(&format!("{domain}.enable"), json!({}));
        }
        browser
    }

    /// Sends one command (to the page's session, or to the browser with `None`) and returns
    /// its result, keeping the events that arrive meanwhile; an error reply fails the test.
    fn send(&mut self, session: Option<&str>, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({"id": id, "method": method, "params": params});
        if let Some(session) = session {
            message["sessionId"] = session.into();
        }
        let mut bytes = serde_json::to_vec(&message).unwrap();
        bytes.push(0);
        if let Err(e) = self.commands.write_all(&bytes) {
            self.fail(&format!("sending {method}: {e}"));
        }
        loop {
            let reply = self.receive(method);
            if reply["id"] == id {
                if let Some(error) = reply.get("error") {
                    self.fail(&format!("{method} failed: {error}"));
                }
                return reply["result"].clone();
            }
        }
    }

    /// Calls `method` on the page.
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        let session = self.session.clone();
        self.send(Some(&session), method, params)
    }

    /// The next message, kept in `events` when it is one.
    fn receive(&mut self, waiting_for: &str) -> Value {
        let message = match self.messages.recv_timeout(PATIENCE) {
            Ok(Ok(message)) => message,
            Ok(Err(e)) => self.fail(&format!("waiting for {waiting_for}: {e}")),
            Err(RecvTimeoutError::Timeout) => self.fail(&format!(
                "no answer to {waiting_for} in {} s",
                PATIENCE.as_secs()
            )),
            Err(RecvTimeoutError::Disconnected) => {
                self.fail(&format!("waiting for {waiting_for}: the pipe is gone"))
            }
        };
        if message.get("method").is_some() {
            self.events.push(message.clone());
        }
        message
    }

    fn fail(&mut self, what: &str) -> ! {
        let status = match self.child.try_wait() {
            Ok(Some(status)) => format!("Chromium exited ({status})"),
            _ => "Chromium still running".to_string(),
        };
        panic!("{what}; {status}; its log: {}", self.log.display())
    }

    /// Opens `url` and waits for its load event; a page that cannot be opened fails the test.
    pub fn navigate(&mut self, url: &str) {
        let seen = self.events.len();
        let navigated = self.call("Page.navigate", json!({"url": url}));
        if let Some(error) = navigated.get("errorText") {
            self.fail(&format!("opening {url}: {error}"));
        }
        let loaded = |events: &[Value]| events.iter().any(|e| e["method"] == "Page.loadEventFired");
        while !loaded(&self.events[seen..]) {
            self.receive(&format!("the load event of {url}"));
        }
    }

    /// The value of the expression `js` in the page (JSON; `null` for `undefined`). A script
    /// that throws fails the test with the exception's text.
    pub fn evaluate(&mut self, js: &str) -> Value {
        let reply = self.call(
            "Runtime.evaluate",
            json!({"expression": js, "returnByValue": true}),
        );
        if let Some(exception) = reply.get("exceptionDetails") {
            let text = exception["exception"]["description"]
                .as_str()
                .or(exception["text"].as_str())
                .unwrap_or("an exception");
            self.fail(&format!("the page threw evaluating `{js}`: {text}"));
        }
        reply["result"].get("value").cloned().unwrap_or(Value::Null)
    }

    /// Waits until the expression `js` is true in the page.
    pub fn wait_until(&mut self, js: &str) {
        let deadline = Instant::now() + PATIENCE;
        while self.evaluate(js) != true {
            if Instant::now() > deadline {
                self.fail(&format!(
                    "`{js}` still false after {} s",
                    PATIENCE.as_secs()
                ));
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// The window as Chromium draws it, a PNG file's bytes.
    pub fn screenshot(&mut self) -> Vec<u8> {
        let shot = self.call(
            "Page.captureScreenshot",
            json!({"format": "png", "fromSurface": true}),
        );
        let png = base64::engine::general_purpose::STANDARD
            .decode(shot["data"].as_str().unwrap())
            .unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "a PNG screenshot");
        png
    }

    /// Every event so far, after a round trip (so all that the page did before is in).
    pub fn events(&mut self) -> &[Value] {
        self.evaluate("0");
        &self.events
    }
}

impl Drop for Chromium {
    /// Asks Chromium to close, and kills it if it has not within a few seconds.
    fn drop(&mut self) {
        let mut bytes = serde_json::to_vec(&json!({"id": 0, "method": "Browser.close"})).unwrap();
        bytes.push(0);
        let _ = self.commands.write_all(&bytes);
        let deadline = Instant::now() + Duration::from_secs(5);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
