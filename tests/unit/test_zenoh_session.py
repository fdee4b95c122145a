"""Zenoh sessions from a config (adapters/zenoh.py): loopback by default, security from the
environment only, errors mapped to ours. Reference: the Zenoh 1.x config keys
(mode, listen.endpoints, connect.endpoints, scouting.multicast.enabled, transport.auth.usrpwd,
transport.link.tls); exact comparisons.
"""

from __future__ import annotations

import socket

import pytest

from vortexhub.adapters.zenoh import (
    LOOPBACK_LISTEN,
    SessionConfig,
    ZenohConfigError,
    ZenohError,
    check_endpoint,
    check_key,
    open_session,
    security_from_env,
)


def test_default_listens_on_loopback_only_without_scouting():
    conf = SessionConfig().to_json()
    assert conf["mode"] == "peer"
    assert conf["listen"]["endpoints"] == [LOOPBACK_LISTEN] == ["tcp/127.0.0.1:0"]
    assert conf["connect"]["endpoints"] == []
    assert conf["scouting"]["multicast"]["enabled"] is False
    assert "transport" not in conf


@pytest.mark.parametrize("endpoint", ["tcp/127.0.0.1:7447", "udp/[::1]:7447",
                                      "tls/localhost:7447", "quic/10.0.0.1:1#iface=lo"])
def test_endpoints_accepted(endpoint):
    assert check_endpoint(endpoint) == endpoint


@pytest.mark.parametrize("endpoint", ["127.0.0.1:7447", "http://x:1", "tcp/h:99999",
                                      "tcp/h", "tcp/a b:1", 7447])
def test_bad_endpoints_refused(endpoint):
    with pytest.raises(ZenohConfigError):
        check_endpoint(endpoint)


@pytest.mark.parametrize("key", ["a/*", "a/**", "/a", "a/", "a//b", "a b", ""])
def test_keys_must_be_concrete(key):
    with pytest.raises(ZenohConfigError):
        check_key(key)


def test_client_mode_needs_a_connect_endpoint():
    with pytest.raises(ZenohConfigError, match="connect"):
        SessionConfig("client").to_json()
    with pytest.raises(ZenohConfigError, match="mode"):
        SessionConfig("router").to_json()


def test_security_from_env(tmp_path):
    assert security_from_env({}) == {}
    pw = tmp_path / "pw"
    pw.write_text("s3cret\n")
    sec = security_from_env({"VORTEXHUB_ZENOH_USER": "u",
                             "VORTEXHUB_ZENOH_PASSWORD_FILE": str(pw)})
    assert sec == {"auth": {"usrpwd": {"user": "u", "password": "s3cret"}}}
    cfg = SessionConfig(security=sec)
    assert "s3cret" not in repr(cfg)                       # never printed
    assert cfg.to_json()["transport"] == sec
    with pytest.raises(ZenohConfigError, match="PASSWORD"):
        security_from_env({"VORTEXHUB_ZENOH_USER": "u"})
    with pytest.raises(ZenohConfigError, match="no file"):
        security_from_env({"VORTEXHUB_ZENOH_TLS_ROOT_CA": str(tmp_path / "none.pem")})
    ca = tmp_path / "ca.pem"
    ca.write_text("x")
    assert security_from_env({"VORTEXHUB_ZENOH_TLS_ROOT_CA": str(ca)}) == \
        {"link": {"tls": {"root_ca_certificate": str(ca)}}}


def test_a_port_in_use_is_our_error():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        with pytest.raises(ZenohError, match="cannot open a Zenoh session"):
            open_session(SessionConfig(listen=[f"tcp/127.0.0.1:{port}"]))


def test_user_password_from_env_is_enforced(tmp_path):
    """A client with the listed password is answered; with another it never connects."""
    import time

    from vortexhub.adapters.zenoh import PeerGone

    users = tmp_path / "users.txt"
    users.write_text("alice:wonder\n")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    srv = open_session(SessionConfig(listen=[f"tcp/127.0.0.1:{port}"], security=security_from_env(
        {"VORTEXHUB_ZENOH_USERS_FILE": str(users), "VORTEXHUB_ZENOH_USER": "alice",
         "VORTEXHUB_ZENOH_PASSWORD": "wonder"})))
    try:
        srv.serve("t/echo", lambda b: b)
        for password, ok in (("wonder", True), ("wrong", False)):
            cli = open_session(SessionConfig(connect=[f"tcp/127.0.0.1:{port}"],
                                             security=security_from_env(
                {"VORTEXHUB_ZENOH_USER": "alice", "VORTEXHUB_ZENOH_PASSWORD": password})))
            try:
                end = time.monotonic() + (5.0 if ok else 2.0)
                while True:  # the connection comes up asynchronously
                    try:
                        answered = cli.call("t/echo", b"hi", 2.0) == b"hi"
                        break
                    except PeerGone:
                        if time.monotonic() > end:
                            answered = False
                            break
                        time.sleep(0.1)
                assert answered is ok, password
            finally:
                cli.close()
    finally:
        srv.close()
