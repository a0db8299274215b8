"""The private layer every other module may use: array and JSON helpers, the validation of
shared options, atomic writes and progress bars. It imports nothing from the package above
the native module and :mod:`cablestatics.errors`."""
