"""Flight layer: aircraft definitions, the JSBSim session, the n_z autopilot and the own-ship state."""

from redcrl_jsbsim.flight.aircraft import AircraftSpec, available_aircraft, load_aircraft
from redcrl_jsbsim.flight.atmosphere import STILL_AIR, TURBULENCE_MODELS, Atmosphere, Gust, wind_from
from redcrl_jsbsim.flight.core import FlightCore
from redcrl_jsbsim.flight.session import InitialConditions
from redcrl_jsbsim.flight.state import OwnshipState
from redcrl_jsbsim.flight.status import FlightStatus

__all__ = ["STILL_AIR", "TURBULENCE_MODELS", "AircraftSpec", "Atmosphere", "FlightCore", "Gust", "wind_from", "FlightStatus", "InitialConditions", "OwnshipState",
           "available_aircraft", "load_aircraft"]
