# Copyright 2026 The sdof_ros authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
A Bokeh server on a thread of its own, serving BokehJS itself: nothing comes from a CDN.

Each browser session gets its own document, made by the function given; they all run on the
server's thread, so what they read from elsewhere must be thread-safe.
"""

import asyncio
import socket
import threading

__all__ = ['LOCAL_ADDRESSES', 'PageServer']

LOCAL_ADDRESSES = ('127.0.0.1', 'localhost', '::1')


def _free_port(address):
    family = socket.AF_INET6 if ':' in address else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        probe.bind((address or '0.0.0.0', 0))
        return probe.getsockname()[1]


class PageServer:
    """
    Serve a Bokeh application at http://address:port/ until stopped.

    Parameters
    ----------
    make_document : callable
        Called with each new session's bokeh.document.Document, on the server's thread.
    address : str
        The address to listen on: 127.0.0.1 keeps the page on this machine; 0.0.0.0 (or '')
        offers it to every network this machine is on.
    port : int
        The TCP port; 0 picks a free one (see :attr:`url`).

    """

    def __init__(self, make_document, address='127.0.0.1', port=8080):
        self._make_document = make_document
        self.address = address
        self.port = port
        self._server = None
        self._loop = None
        self._thread = None
        self._ready = threading.Event()
        self._error = None

    @property
    def url(self):
        """Return the page's address, with the port actually bound."""
        # Every address of this machine: the page is on its loopback too (IPv6 for '::', which
        # tornado binds to IPv6 only).
        host = {'': '127.0.0.1', '0.0.0.0': '127.0.0.1', '::': '::1'}.get(self.address,
                                                                          self.address)
        if ':' in host:
            host = f'[{host}]'
        return f'http://{host}:{self.port}/'

    def start(self, timeout=30.0):
        """
        Start serving on a new thread; return once the port is bound.

        Parameters
        ----------
        timeout : float
            Seconds to wait for the server to start.

        Returns
        -------
        str
            :attr:`url`.

        Raises
        ------
        OSError
            If the port cannot be bound (in use, not allowed).
        RuntimeError
            If the server did not start in time.

        """
        self._thread = threading.Thread(target=self._serve, name='sdof_page_server',
                                        daemon=True)
        self._thread.start()
        if not self._ready.wait(timeout):
            raise RuntimeError(f'the page server did not start in {timeout:g} s')
        if self._error is not None:
            raise self._error
        return self.url

    def _serve(self):
        # Imported here: Bokeh and tornado are needed only by a process that serves the page.
        from bokeh.application import Application
        from bokeh.application.handlers.function import FunctionHandler
        from bokeh.server.server import BaseServer
        from bokeh.server.tornado import BokehTornado
        from bokeh.settings import settings
        from tornado.httpserver import HTTPServer
        from tornado.ioloop import IOLoop
        from tornado.netutil import bind_sockets

        class NoDelayBokehTornado(BokehTornado):
            # Bokeh sends each message as three websocket frames or more (header, metadata,
            # content). With Nagle's algorithm, which tornado turns back on for a websocket,
            # all but the first wait for the browser's delayed ACK: some 40 ms a message, far
            # longer than a frame of the page.
            def new_connection(self, protocol, handler, application_context, session):
                if handler.ws_connection is not None:   # None: the browser left already
                    handler.set_nodelay(True)
                return super().new_connection(protocol, handler, application_context, session)

        # BokehJS from this server's /static, whatever BOKEH_RESOURCES says: the page must
        # work with no internet.
        settings.resources.set_value('server')
        asyncio.set_event_loop(asyncio.new_event_loop())
        self._loop = IOLoop.current()
        sockets = []
        try:
            if self.port == 0:
                self.port = _free_port(self.address)
            sockets = bind_sockets(self.port, self.address or None)
            # The websocket is accepted from the names of this machine only, unless the page
            # is offered to the network: then from any host.
            origins = (['*'] if self.address not in LOCAL_ADDRESSES else
                       [f'{host}:{self.port}' for host in ('127.0.0.1', 'localhost', '[::1]')])
            application = NoDelayBokehTornado(
                {'/': Application(FunctionHandler(self._make_document))},
                extra_websocket_origins=origins)
            http_server = HTTPServer(application)
            http_server.add_sockets(sockets)
            self._server = BaseServer(self._loop, application, http_server)
        except Exception as error:  # noqa: B902 - start() reports whatever stopped the server
            for bound in sockets:
                bound.close()
            self._error = error
            self._ready.set()
            return
        self._server.start()
        self._ready.set()
        self._loop.start()
        self._loop.close(all_fds=True)

    def session_count(self):
        """
        Return how many browser sessions the server holds now.

        Returns
        -------
        int

        """
        if self._server is None:
            return 0
        return sum(len(context.sessions)
                   for context in self._server._tornado._applications.values())

    def stop(self, timeout=10.0):
        """
        Stop serving and wait for the thread to end.

        Parameters
        ----------
        timeout : float
            Seconds to wait for the server's thread.

        """
        if self._loop is None or self._thread is None:
            return

        def shut_down():
            self._server.stop()
            self._loop.stop()

        self._loop.add_callback(shut_down)
        self._thread.join(timeout)
        self._thread = None
