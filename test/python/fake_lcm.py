"""An LCM stand-in for the Python client's tests: keeps what is published and the handlers."""


class FakeLcm:
    def __init__(self):
        self.published, self.handlers = [], {}

    def subscribe(self, channel, handler):
        self.handlers[channel] = handler

    def publish(self, channel, data):
        self.published.append((channel, data))
