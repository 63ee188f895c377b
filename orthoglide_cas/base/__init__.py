"""The bottom layer: exceptions, exact numbers, input limits, JSON output, the strict
text parser and the paper's data. It imports nothing else from the package."""
