"""The QoS profiles of the graph's topics (one place, so that publishers and subscribers always match)."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# The motor/gear exchange is lock-step, one block in flight: reliable, and latched so that a peer that
# (re)joins late still gets the pending block instead of deadlocking the exchange.
EXCHANGE = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Measurement streams (accelerations, speed): reliable with 10 s of 5 ms blocks of history, so that a
# recorder or detector that falls behind for a moment loses nothing.
STREAM = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=2000, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)
# Ground truth and other state: latched, sent on change.
STATE = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.TRANSIENT_LOCAL)
