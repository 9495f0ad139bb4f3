"""Pure core of hyoka: algorithms and value types, no I/O, no asyncio, no Zenoh."""
