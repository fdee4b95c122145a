"""The Python SDK of remote peers: serve a bus plugin from another process over Zenoh.

```python
from vortexhub.remote import serve
serve(MyModel("gust"), key="vortexhub/peers/gust", listen=["tcp/127.0.0.1:7450"])
```

The scenario names the same key in a ``remote`` plugin
(``plugins: {gust: {use: remote, config: {key: vortexhub/peers/gust,
connect: [tcp/127.0.0.1:7450]}}}``). The wire protocol, for peers in other languages, is in
``docs/remote.md``.
"""

from vortexhub.remote.peer import PeerServer, serve

__all__ = ["PeerServer", "serve"]
