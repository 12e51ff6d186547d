"""The vehicle's read-only parameters: PARAM_REQUEST_LIST / PARAM_REQUEST_READ / PARAM_SET -> PARAM_VALUE."""

from __future__ import annotations

from collections.abc import Mapping

from pymavlink.dialects.v20.common import MAV_PARAM_TYPE_REAL32


class ParamTable:
    """Parameters by name (at most 16 characters), answered as REAL32; PARAM_SET reports the unchanged value."""

    def __init__(self, mav, system_id: int) -> None:
        self._mav = mav
        self._values: dict[str, float] = {"SYSID_THISMAV": float(system_id)}

    def update(self, params: Mapping[str, float]) -> None:
        self._values.update({name[:16]: float(value) for name, value in params.items()})

    def send_all(self) -> None:
        for index in range(len(self._values)):
            self._send(index)

    def on_read(self, message) -> None:
        index = message.param_index if message.param_index >= 0 else self._index_of(message.param_id)
        if 0 <= index < len(self._values):
            self._send(index)

    def on_set(self, message) -> None:
        index = self._index_of(message.param_id)
        if index >= 0:
            self._send(index)

    def _index_of(self, param_id: str) -> int:
        names = list(self._values)
        return names.index(param_id) if param_id in names else -1

    def _send(self, index: int) -> None:
        name = list(self._values)[index]
        self._mav.send(self._mav.param_value_encode(name.encode("ascii"), self._values[name], MAV_PARAM_TYPE_REAL32,
                                                    len(self._values), index))


def episode_params(r_det_m: float, n_threats: int, decision_period_s: float) -> dict[str, float]:
    """The read-only parameters a ground station lists: what this episode is, in 16-character names."""
    return {"RCRL_RDET_M": r_det_m, "RCRL_N_THREATS": float(n_threats), "RCRL_DT_S": decision_period_s}
