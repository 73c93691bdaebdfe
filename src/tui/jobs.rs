//! Work that can take longer than a frame, run off the UI thread.
//!
//! A [`Job`] runs one computation on its own thread and hands its result back through a
//! channel; the event loop polls it between frames, so keys are answered while it works. A job
//! reports its progress (shown as "working… n %") and is cancelled when dropped: starting a new
//! job of the same kind supersedes the old one, whose thread then stops at its next check
//! and whose result, if any, is never read.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use crate::plan::analysis::Observer;

/// Progress and cancellation shared between a job and its thread.
#[derive(Debug, Default)]
pub struct Progress {
    /// Per mille done.
    done: AtomicU32,
    cancelled: AtomicBool,
}

impl Progress {
    /// Whole percent done, 0 to 100.
    #[must_use]
    pub fn percent(&self) -> u32 {
        self.done.load(Ordering::Relaxed).min(1000) / 10
    }

    /// Asks the thread to stop.
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::Relaxed);
    }
}

impl Observer for Progress {
    fn progress(&self, fraction: f64) {
        let per_mille = (fraction.clamp(0.0, 1.0) * 1000.0).round();
        // A fraction in [0, 1] times 1000 fits a u32.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        self.done.store(per_mille as u32, Ordering::Relaxed);
    }

    fn cancelled(&self) -> bool {
        self.cancelled.load(Ordering::Relaxed)
    }
}

/// What polling a job found.
#[derive(Debug)]
pub enum Poll<T> {
    /// Still working.
    Pending,
    /// Finished with this result.
    Done(T),
    /// The thread ended without a result (cancelled, or it panicked).
    Failed,
}

/// One computation on its own thread.
#[derive(Debug)]
pub struct Job<T> {
    rx: Receiver<Option<T>>,
    progress: Arc<Progress>,
}

impl<T: Send + 'static> Job<T> {
    /// Starts `work` on a new thread; it should check `progress.cancelled()` now and then
    /// and return `None` once cancelled.
    #[must_use]
    pub fn spawn(work: impl FnOnce(&Progress) -> Option<T> + Send + 'static) -> Self {
        let (tx, rx) = channel();
        let progress = Arc::new(Progress::default());
        let shared = Arc::clone(&progress);
        std::thread::spawn(move || {
            let out = work(&shared);
            // The receiver is gone when the job was superseded: nothing to do then.
            let _ = tx.send(out);
        });
        Self { rx, progress }
    }

    /// Takes the result if it is ready.
    pub fn poll(&self) -> Poll<T> {
        match self.rx.try_recv() {
            Ok(Some(out)) => Poll::Done(out),
            Ok(None) | Err(TryRecvError::Disconnected) => Poll::Failed,
            Err(TryRecvError::Empty) => Poll::Pending,
        }
    }

    /// Waits up to `timeout` for the result (for a job expected to finish within a frame).
    pub fn wait(&self, timeout: std::time::Duration) -> Poll<T> {
        match self.rx.recv_timeout(timeout) {
            Ok(Some(out)) => Poll::Done(out),
            Ok(None) | Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => Poll::Failed,
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => Poll::Pending,
        }
    }

    /// Whole percent done.
    #[must_use]
    pub fn percent(&self) -> u32 {
        self.progress.percent()
    }
}

impl<T> Drop for Job<T> {
    fn drop(&mut self) {
        self.progress.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn a_dropped_job_is_cancelled_and_a_finished_one_is_read() {
        let job = Job::spawn(|p: &Progress| {
            p.progress(0.5);
            Some(42)
        });
        let mut got = None;
        for _ in 0..200 {
            if let Poll::Done(x) = job.wait(Duration::from_millis(10)) {
                got = Some(x);
                break;
            }
        }
        assert_eq!(got, Some(42));
        let (seen_tx, seen_rx) = channel();
        let slow = Job::spawn(move |p: &Progress| {
            while !p.cancelled() {
                std::thread::sleep(Duration::from_millis(1));
            }
            let _ = seen_tx.send(());
            None::<u8>
        });
        drop(slow);
        assert!(seen_rx.recv_timeout(Duration::from_secs(5)).is_ok());
    }
}
