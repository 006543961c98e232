"""Any model file: POMDPX or Cassandra ``.pomdp``, dense or, when it would not fit, sparse."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

from .cassandra import read_cassandra
from .factored import sparse_from
from .model import max_model_bytes, model_bytes
from .pomdpx import POMDPXError, _Reader


def read_model(path, terminal_states: Sequence[str] = (), *, normalize: bool = False, sparse: bool | None = None):
    """A POMDP from a POMDPX or a Cassandra ``.pomdp`` file, told apart by the suffix (``.pomdp``)
    or, for any other suffix, by whether the file starts as XML. A POMDPX file is read into the
    sparse model (:mod:`.factored`) when ``sparse``, or, by default, when its dense tables would
    not fit (:func:`~.model.max_model_bytes`)."""
    path = Path(path)
    if path.suffix.lower() == ".pomdp":
        return read_cassandra(path, terminal_states, normalize=normalize)
    if path.suffix.lower() not in (".pomdpx", ".xml"):
        try:
            with path.open("rb") as f:
                head = f.read(256).lstrip()
        except OSError as exc:
            raise POMDPXError(f"{path}: cannot read: {exc.strerror}") from None
        if not head.startswith(b"<"):
            return read_cassandra(path, terminal_states, normalize=normalize)
    reader = _Reader(path, normalize)
    if sparse is None:
        sparse = model_bytes(*reader.sizes()) > max_model_bytes()
    if sparse:
        return sparse_from(reader, path.stem, terminal_states)
    return reader.build(path.stem, terminal_states)
