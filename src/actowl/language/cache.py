"""An on-disk cache of chat-completion replies, so that experiment runs are reproducible and cheap.

Each entry is one JSON file named by the SHA-256 of the canonical JSON of the request (model,
messages, temperature, max_tokens: what decides the reply, not where it was sent). Writes are
atomic (a temporary file in the same folder, then :func:`os.replace`), so an interrupted run
never leaves a half-written entry, and several processes may share one folder.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)


def canonical_json(request: Mapping[str, Any]) -> str:
    """The request as JSON with sorted keys and no insignificant whitespace."""
    return json.dumps(request, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def request_key(request: Mapping[str, Any]) -> str:
    """SHA-256 hex digest of :func:`canonical_json` of ``request``."""
    return hashlib.sha256(canonical_json(request).encode("utf-8")).hexdigest()


class ResponseCache:
    """Replies stored one file per request under ``directory``.

    Parameters
    ----------
    directory : str or Path
        Created on first write if missing.
    """

    def __init__(self, directory: str | os.PathLike[str]):
        self.directory = Path(directory)

    def path_for(self, request: Mapping[str, Any]) -> Path:
        return self.directory / f"{request_key(request)}.json"

    def get(self, request: Mapping[str, Any]) -> str | None:
        """The stored reply text for ``request``, or ``None`` (missing or unreadable entry)."""
        path = self.path_for(request)
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            return None
        except (OSError, ValueError) as exc:
            log.warning("ignoring unreadable cache entry %s (%s)", path, exc)
            return None
        reply = data.get("reply") if isinstance(data, dict) else None
        if not isinstance(reply, str) or data.get("request") != json.loads(canonical_json(request)):
            log.warning("ignoring cache entry %s: it does not match the request", path)
            return None
        return reply

    def put(self, request: Mapping[str, Any], reply: str) -> None:
        """Store ``reply`` for ``request`` atomically; a failure to write is logged, not raised."""
        path = self.path_for(request)
        entry = {"request": json.loads(canonical_json(request)), "reply": reply}
        tmp_name: str | None = None
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            fd, tmp_name = tempfile.mkstemp(prefix=".tmp-", suffix=".json", dir=self.directory)
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                json.dump(entry, handle, ensure_ascii=False, indent=1, sort_keys=True)
            os.replace(tmp_name, path)
            tmp_name = None
        except OSError as exc:
            log.warning("could not write cache entry %s (%s)", path, exc)
        finally:
            if tmp_name is not None:
                try:
                    os.unlink(tmp_name)
                except OSError:
                    pass

    def __len__(self) -> int:
        if not self.directory.is_dir():
            return 0
        return sum(1 for p in self.directory.glob("*.json") if not p.name.startswith(".tmp-"))
