"""Drive an FMU by hand through fmpy's FMI 2.0 API, keeping the FMU's log messages."""

from __future__ import annotations

import contextlib
import pathlib
from ctypes import byref
from typing import Any

from fmpy import calloc, extract, free, read_model_description  # type: ignore[attr-defined]
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)


class HostedFMU:
    """One instance of an FMU in fmpy, with its messages in ``log`` as (status, text)."""

    def __init__(self, fmu: str | pathlib.Path, unzipdir: str | None = None) -> None:
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.unzipdir = unzipdir or extract(str(fmu))
        self.log: list[tuple[int, str]] = []

        def logger(env: Any, name: Any, status: int, category: Any, message: bytes) -> None:
            self.log.append((int(status), message.decode("utf-8", "replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        try:  # fmpy's proxy formats the variadic C message before it reaches Python
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(byref(cb))
        except Exception:  # pragma: no cover - older fmpy
            pass
        self._cb = cb  # keep the callbacks alive as long as the instance
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="crane",
        )
        self.fmu.instantiate(callbacks=cb, loggingOn=True)

    def init(self, start_time: float = 0.0, **params: float) -> None:
        self.fmu.setupExperiment(startTime=start_time)
        self.fmu.enterInitializationMode()
        for k, v in params.items():
            if isinstance(v, bool):
                self.fmu.setBoolean([self.vr[k]], [v])
            elif self.types[k] == "Integer":
                self.fmu.setInteger([self.vr[k]], [int(v)])
            else:
                self.fmu.setReal([self.vr[k]], [float(v)])
        self.fmu.exitInitializationMode()

    def set(self, **inputs: float) -> None:
        for k, v in inputs.items():
            self.fmu.setReal([self.vr[k]], [float(v)])

    def get(self, *names: str) -> list[float]:
        return list(self.fmu.getReal([self.vr[n] for n in names]))

    def step(self, t: float, h: float) -> None:
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.fmu.terminate()
        self.fmu.freeInstance()
