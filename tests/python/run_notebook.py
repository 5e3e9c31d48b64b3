#!/usr/bin/env python3
"""Executes a notebook with nbclient (a cell that raises fails it): run_notebook.py NOTEBOOK [TIMEOUT_S]."""
import pathlib
import sys
import time

import nbclient
import nbformat


def main():
    path = pathlib.Path(sys.argv[1]).resolve()
    timeout = int(sys.argv[2]) if len(sys.argv) > 2 else 120
    notebook = nbformat.read(path, as_version=4)
    start = time.monotonic()
    client = nbclient.NotebookClient(notebook, timeout=timeout, kernel_name="python3",
                                     resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    for cell in notebook.cells:
        for output in cell.get("outputs", []):
            if output.get("output_type") == "stream" and output.get("name") == "stdout":
                sys.stdout.write(output["text"])
    print(f"{path.name}: executed in {time.monotonic() - start:.1f} s")


if __name__ == "__main__":
    main()
