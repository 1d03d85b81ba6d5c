"""The routers of the HTTP API (:func:`actowl.app.server.create_app` includes them in order).

==========================  ==================================================================
:mod:`.page`                ``/``, ``/static/{name}``, ``/docs``, ``GET /api/scene``
:mod:`.questions`           ``GET /api/question``, ``POST /api/answer``, ``/api/clarify``,
                            ``/api/skip``, ``/api/undo``
:mod:`.ownership`           ``GET /api/ownership``, ``POST /api/resolve``, ``GET /api/log``,
                            ``GET /api/answers``
:mod:`.objects`             ``POST /api/objects``, ``PATCH``/``DELETE /api/objects/{id}``,
                            ``POST /api/objects/{id}/owner``
:mod:`.replies`             ``POST /api/reply`` (questions of other kinds, docs/kinds.md)
==========================  ==================================================================

Each module's ``router(api, routes=None)`` makes its routes for one application, on
``routes`` or on a new :class:`fastapi.APIRouter`: the request bodies are made for the store's
scene (:mod:`.models`), and the state every router shares (the session, the read-outs, the
token) is one :class:`~.common.Api`, kept as ``app.state.api``. ``create_app`` makes them on the
application's own router rather than including routers: FastAPI 0.110's ``include_router``
builds every route a second time, and later versions keep an included router as one lazy
route of its own, which the guard's route check and the 405's ``Allow`` header do not see
into.
"""

from actowl.app.routes import objects, ownership, page, questions, replies

#: The routers in the order they are made (the order of the schema's paths).
ROUTERS = (page, questions, ownership, objects, replies)
