"""The run's TensorBoard log (RUN_DIR/tb/), written here, synchronously: one event file per session, each
episode's scalars appended whole and fsynced (:func:`~redcrl_jsbsim.atomic.append_durably`), so a failed
write is an OSError naming the file in the training loop (not a traceback from a writer thread) and leaves
no torn record. The records are TensorBoard's own (``Event`` protos, TFRecord framing): TensorBoard,
``tbparse`` and ``EventAccumulator`` read them as those of ``SummaryWriter.add_scalar``.

A resume first cuts every event file back to the checkpoint's step (:func:`trim_events`), so the episodes it
plays again are not logged twice: the log holds one point per episode after any number of resumes.
"""

from __future__ import annotations

import io
import os
import socket
import time
from collections.abc import Iterable, Mapping
from pathlib import Path

from tensorboard.backend.event_processing.event_file_loader import RawEventFileLoader
from tensorboard.compat.proto.event_pb2 import Event
from tensorboard.compat.proto.summary_pb2 import Summary
from tensorboard.summary.writer.record_writer import RecordWriter

from redcrl_jsbsim.atomic import append_durably, make_folder, write_atomically

EVENT_FILE_PREFIX = "events.out.tfevents."


class EventLog:
    """A new event file in ``tb_dir`` for this session; :meth:`write` appends one step's scalars."""

    def __init__(self, tb_dir: Path) -> None:
        try:
            make_folder(tb_dir)
        except OSError as exc:
            raise OSError(exc.errno, exc.strerror, str(tb_dir)) from None
        # TensorBoard reads a folder's event files in name order: the session number after the time keeps two
        # sessions of one second (train.main called twice in one process) in the order they ran, and unique.
        stamp, session = int(time.time()), sum(1 for _ in tb_dir.glob(f"{EVENT_FILE_PREFIX}*"))
        name = lambda n: f"{EVENT_FILE_PREFIX}{stamp:010d}.{n:06d}.{socket.gethostname()}.{os.getpid()}"  # noqa: E731
        while (tb_dir / name(session)).exists():
            session += 1
        self.file = tb_dir / name(session)
        self._append([Event(wall_time=time.time(), file_version="brain.Event:2")])

    def write(self, scalars: Mapping[str, float], step: int) -> None:
        """The scalars of one step (an episode), all or none."""
        values = [Summary.Value(tag=tag, simple_value=float(value)) for tag, value in scalars.items()]
        self._append([Event(wall_time=time.time(), step=step, summary=Summary(value=values))])

    def _append(self, events: Iterable[Event]) -> None:
        append_durably(self.file, _records(e.SerializeToString() for e in events))


def _records(serialized: Iterable[bytes]) -> bytes:
    buffer = io.BytesIO()
    writer = RecordWriter(buffer)
    for record in serialized:
        writer.write(record)
    return buffer.getvalue()


def trim_events(tb_dir: Path, last_step: int) -> None:
    """Drop the scalars of steps after ``last_step`` from every event file in ``tb_dir`` (each rewritten
    atomically; a torn last record is dropped too)."""
    for file in sorted(tb_dir.glob(f"{EVENT_FILE_PREFIX}*")):
        if not file.is_file():
            continue
        records = list(RawEventFileLoader(str(file)).Load())
        kept = [r for r in records if not _after(r, last_step)]
        if len(kept) < len(records) or file.stat().st_size != len(_records(records)):
            data = _records(kept)
            write_atomically(file, lambda handle: handle.write(data))


def _after(record: bytes, last_step: int) -> bool:
    event = Event.FromString(record)
    return event.HasField("summary") and event.step > last_step
