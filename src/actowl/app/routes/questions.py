# The request bodies are made per store (api_models), so mypy sees their classes as
# variables, not types.
# mypy: disable-error-code="valid-type,attr-defined,typeddict-item"
"""Questions and answers: ``GET /api/question``, ``POST /api/answer``, ``/api/clarify``,
``/api/confirm``, ``/api/skip`` and ``/api/undo``.

An answer understood below the confirmation threshold is not stored: its reply carries
``confirm`` (``{"object", "owner", "confidence", "question": "So it's Mei's?"}``, the
caller's own) and ``POST /api/confirm`` answers it. An answer that defers ("ask Mei")
carries ``suggest``; ``GET /api/question?responder=mei`` then asks Mei about that object.

A write may name its client (``X-Actowl-Client``, :data:`~actowl.app.routes.common.Client`):
the clarification an answer raises is then that client's, the reply of an answer carries
only its caller's clarification, and an undo takes back the caller's own last answer
(:mod:`actowl.app.session`, "Several people at once").
"""

import re
from typing import Annotated, Any

from fastapi import APIRouter, Header, Query
from fastapi.responses import Response

from actowl.app.routes.common import (
    BODY_WRITE,
    MAX_NAME,
    Api,
    ApiError,
    Client,
    JSONText,
    error_replies,
    json_bytes,
)
from actowl.scenes.scene import SceneError


def router(api: Api, routes: APIRouter | None = None) -> APIRouter:
    """The question, the answers, the clarification, skips and undo.

    Made on ``routes`` (``create_app`` gives the application's own router; default: a new
    :class:`~fastapi.APIRouter`), which is returned."""
    routes = APIRouter() if routes is None else routes
    session, token, models = api.session, api.token, api.models
    AnswerIn, ObjectIn, UndoIn, ClarifyIn, ConfirmIn = (
        models.AnswerIn, models.ObjectIn, models.UndoIn, models.ClarifyIn, models.ConfirmIn
    )  # fmt: skip
    guarded, check_object, check_person = api.guarded, api.check_object, api.check_person

    # the owners a question may name, in the schema (so a client knows the valid values)
    owner_names = "|".join(re.escape(o) for o in session.scene.owners)
    person_pattern = f"^(?:{owner_names})$"
    people_pattern = rf"^\s*(?:{owner_names})\s*(?:,\s*(?:{owner_names})\s*)*$"

    @routes.get(
        "/api/question",
        summary="The next question",
        responses=error_replies(422),
        response_model=dict[str, Any],
    )
    async def get_question(
        present: Annotated[
            str | None,
            Query(
                max_length=4096,
                pattern=people_pattern,
                description="Who may be asked, comma-separated owners "
                "(default: everyone); with the settings' kinds the reply's 'responder' "
                "is the one chosen.",
            ),
        ] = None,
        responder: Annotated[
            str | None,
            Query(
                min_length=1,
                max_length=MAX_NAME,
                pattern=person_pattern,
                description="Who will answer (an owner).",
            ),
        ] = None,
    ) -> Response:
        """The best next question in natural language, or ``done: true`` and why: its
        ``kind``, ``objects``, the ``owner`` asked about, ``reference`` and the ``responder``
        to ask (docs/kinds.md; a reply to a kind other than ``whose`` goes to
        ``POST /api/reply``).

        With ``responder``: an object someone deferred to that person about ("ask Mei") comes
        first. Phrasing it may wait for the language backend (within its deadline); every
        other endpoint answers meanwhile."""
        if responder is not None:
            check_person(responder, "responder")
            if session.suggested_for(responder) is not None:
                return JSONText(json_bytes(guarded(lambda: suggested_question(responder))))
        if present is None:
            return await api.served("question", api.question_of)
        people = tuple(dict.fromkeys(p.strip() for p in present.split(",") if p.strip()))
        for p in people:
            check_person(p, "present")
        if not people:
            raise ApiError(422, "present: name at least one owner")
        return await api.served(
            "question?present=" + ",".join(people), lambda live: api.question_of(live, people)
        )

    def suggested_question(responder: str) -> dict[str, Any]:
        q = session.question(responder=responder)
        if q is None:
            return api.question_data()
        return {"done": False, "object": q.object_id, "text": q.text, "suggested": True}

    @routes.post(
        "/api/answer",
        summary="Post an answer",
        responses=error_replies(404, 409, *BODY_WRITE),
        response_model=dict[str, Any],
    )
    def post_answer(
        body: AnswerIn,
        idempotency_key: Annotated[
            str | None,
            Header(
                alias="Idempotency-Key",
                min_length=1,
                max_length=MAX_NAME,
                pattern=r"^[\x21-\x7e]+$",
                description="Give the same key when retrying: the answer is stored once.",
            ),
        ] = None,
        client: Client = None,
    ) -> Response:
        """Free text (``text`` + ``responder``) or structured (``answer``: owner or shared).

        The reply says what the answer was understood as (``effect``: tell, skip for "I don't
        know", none when not understood) and the updated ownership. With an
        ``Idempotency-Key`` header a retried request is stored once (``replayed: true`` on
        the retries); the same key with another body is refused with 409.
        """

        def run() -> Response:
            check_object(body.object)
            check_person(body.responder, "responder")
            if body.answer is not None:
                try:
                    outcome = session.answer_structured(
                        body.object, body.answer, body.responder, idempotency_key=idempotency_key,
                        client=client,
                    )  # fmt: skip
                except SceneError as exc:
                    if "answer:" not in exc.problems[0]:
                        raise
                    raise ApiError(
                        422, f"answer: {body.answer!r} is not an owner of this scene (nor 'shared')"
                    ) from None
            elif body.text is not None and body.text.strip():
                outcome = session.answer(
                    body.object, body.text, body.responder, idempotency_key=idempotency_key,
                    client=client,
                )  # fmt: skip
            else:
                raise ApiError(422, "give 'text' (with 'responder') or 'answer'")
            reply = answer_reply(body.object, outcome, body.responder, client)
            return JSONText(json_bytes(reply))

        return guarded(run)

    def clarification_data(responder: str | None, client: str | None) -> dict[str, Any] | None:
        """The caller's open clarification (never another person's)."""
        c = session.clarification_of(responder=responder, client=client)
        if c is None:
            return None
        return {"object": c.object_id, "question": c.text, "candidates": list(c.candidates)}

    def answer_reply(
        object_id: str, outcome: Any, responder: str | None, client: str | None
    ) -> dict[str, Any]:
        ownership = api.ownership_data()
        return {
            "object": object_id,
            "effect": outcome.effect,
            "owner": outcome.owner,
            "confidence": round(outcome.confidence, 6),
            "reason": outcome.reason,
            "seq": outcome.event.seq,
            "replayed": outcome.replayed,
            "ownership": ownership["objects"],
            "rebuilding": ownership["rebuilding"],
            "question": api.question_data(),
            "clarification": clarification_data(responder, client),
            "confirm": confirm_data(responder, client),
            "suggest": getattr(outcome, "suggest", None),
        }

    def confirm_data(responder: str | None, client: str | None) -> dict[str, Any] | None:
        """The caller's open confirmation ("So it's Mei's?"), never another person's."""
        c = session.confirmation_of(responder=responder, client=client)
        return None if c is None else c.to_json()

    @routes.post(
        "/api/confirm",
        summary="Answer the confirmation question",
        responses=error_replies(409, *BODY_WRITE),
    )
    def post_confirm(body: ConfirmIn, client: Client = None) -> dict[str, Any]:
        """Reply to "So it's Mei's?" (the ``confirm`` of an answer's reply).

        "yes" stores the owner (the reply is that answer's, ``effect: tell``); "no" stores
        nothing (``effect: none``, ``confirmed: false``; the object is asked again); any
        other reply is read as a new answer about the object. 409 when the caller has no
        confirmation open. Whose it is follows ``/api/clarify``: the ``X-Actowl-Client``'s,
        else the ``responder``'s, else the last one opened without a client."""

        def run() -> dict[str, Any]:
            check_person(body.responder, "responder")
            c = session.confirmation_of(responder=body.responder, client=client)
            if c is None:
                raise ApiError(409, "no confirmation is open: there is nothing to answer")
            try:
                outcome = session.confirm(body.text, responder=body.responder, client=client)
            except ValueError as exc:  # answered meanwhile by another request of theirs
                raise ApiError(409, str(exc)) from None
            if outcome is None:
                ownership = api.ownership_data()
                return {"object": c.object_id, "effect": "none", "owner": "unknown",
                        "confirmed": False, "ownership": ownership["objects"],
                        "question": api.question_data(),
                        "confirm": confirm_data(c.responder, c.client)}  # fmt: skip
            reply = answer_reply(c.object_id, outcome, c.responder, c.client)
            reply["confirmed"] = outcome.effect == "tell" and outcome.owner == c.owner
            return reply

        return guarded(run)

    @routes.post(
        "/api/clarify",
        summary="Answer the clarification question",
        responses=error_replies(409, *BODY_WRITE),
    )
    def post_clarify(body: ClarifyIn, client: Client = None) -> dict[str, Any]:
        """Reply to the question an answer raised ("Who is your dad: taro or jiro?").

        The reply is stored as that person's relation (used for every later answer) and the
        waiting answer is read again with it; the reply is that answer's, as for
        ``/api/answer``. 409 when no clarification is open, 422 when the reply names none of
        the candidates (the question stays open).

        The question answered is the caller's: the one an answer with the same
        ``X-Actowl-Client`` raised (asked of ``responder`` when the body names one), else,
        from a request without a client, the ``responder``'s; a request naming neither
        answers the last question raised without a client.
        """

        def run() -> dict[str, Any]:
            check_person(body.responder, "responder")
            c = session.clarification_of(responder=body.responder, client=client)
            if body.responder is None and client is None:
                c = session.clarification
            if c is None:
                raise ApiError(409, "no clarification is open: there is nothing to answer")
            try:
                outcome = session.clarify(body.text, responder=body.responder, client=client)
            except ValueError as exc:  # answered meanwhile by another request of theirs
                raise ApiError(409, str(exc)) from None
            if outcome is None:
                raise ApiError(422, f"the reply names none of {', '.join(c.candidates)}: {c.text}")
            return answer_reply(c.object_id, outcome, c.responder, c.client)

        return guarded(run)

    ProfileIn = models.ProfileIn

    @routes.post(
        "/api/profile",
        summary="Tell who someone is",
        responses=error_replies(*BODY_WRITE),
    )
    def post_profile(body: ProfileIn) -> dict[str, Any]:
        """Log a profile statement ("Taro is a student", "Jiro is a child", "Hanako likes
        cooking"): the owner's profile and the owner prior it gives (docs/profiles.md).
        Text that is no such statement logs nothing: ``noted`` is false, ``reason`` says why."""

        def run() -> dict[str, Any]:
            reason = None
            try:
                told = session.tell_profile(body.text)
            except SceneError as exc:  # a statement the scene's profile rules refuse
                told, reason = None, str(exc).splitlines()[0]
            if told is None:  # nothing logged, as an answer that is not understood
                return {
                    "noted": False,
                    "reason": reason
                    or 'not a profile statement about an owner (e.g. "Taro is a student")',
                    "seq": None,
                    "who": None,
                    "profile": None,
                    "question": api.question_data(),
                }
            who, _, event = told
            return {
                "noted": True,
                "reason": None,
                "seq": event.seq,
                "who": who,
                "profile": event.data["profile"],
                "question": api.question_data(),
            }

        return guarded(run)

    @routes.post("/api/skip", summary="Skip an object", responses=error_replies(404, *BODY_WRITE))
    def post_skip(body: ObjectIn, client: Client = None) -> dict[str, Any]:
        """Mark the object as asked without an answer; it is not asked again."""

        def run() -> dict[str, Any]:
            check_object(body.object)
            event = session.skip(body.object, client=client)
            return {"seq": event.seq, "question": api.question_data()}

        return guarded(run)

    # Without a token the body ``{}`` (and its JSON type) is required: that is what keeps a
    # page of another site from undoing answers. With one, a POST without a body still works.
    @routes.post(
        "/api/undo",
        summary="Undo the last answer",
        responses=error_replies(409, *BODY_WRITE),
        openapi_extra={"requestBody": {"required": True}} if token is None else None,
    )
    def post_undo(body: UndoIn | None = None, client: Client = None) -> dict[str, Any]:
        """Undo the last answer or skip (logged as an undo event). The body is ``{}``, sent
        as ``application/json``; a server with a token also takes a POST without a body.

        With an ``X-Actowl-Client`` header, or a ``responder`` in the body, it undoes that
        caller's own last answer, skip or owner change not undone yet (409 when they have
        none); without either, the last one of anybody's."""
        responder = None if body is None else body.responder

        def run() -> dict[str, Any]:
            check_person(responder, "responder")
            event = session.undo(responder=responder, client=client)
            if event is None and (responder or client):
                whose = responder or "this client"
                if responder and client:
                    whose += " through this client"
                raise ApiError(409, f"nothing to undo: {whose} gave no answer, skip or owner "
                                    "change that is not undone yet")  # fmt: skip
            if event is None:
                raise ApiError(409, "nothing to undo")
            return {"seq": event.seq, "undid": event.data["undoes"], "object": event.object_id,
                    "question": api.question_data()}  # fmt: skip

        return guarded(run)

    return routes
