"""The drivetrain description's file format, which the simulator and the detector both read (``files``)."""
