"""Instantiating an extracted FMU with fmpy's low-level API and a logger that
keeps the FMU's messages (the ELHASPA masters read the reason of a
discarded step from them)."""

from __future__ import annotations

from fmpy import calloc, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2StepFinishedTYPE)


def instantiate(md, unzipdir, name, messages: list):
    """An instantiated FMU2Slave of ``md`` in ``unzipdir``; its log messages
    are appended to ``messages``. Keep the returned slave alive while in use
    (it holds the callbacks)."""
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)

    def logger(env, instance, status, category, message):
        messages.append(message.decode("utf-8", "replace"))

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    cb.stepFinished = fmi2StepFinishedTYPE()
    fmu._elhaspa_callbacks = cb  # keep the ctypes objects alive
    fmu.instantiate(callbacks=cb)
    return fmu
