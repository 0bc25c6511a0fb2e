"""rospy publishers in synchronous mode, for messages on the lockstep's critical path."""
from __future__ import annotations

import warnings
from typing import Optional

import rospy


def publisher(topic: str, msg_class, queue_size: Optional[int], **kw) -> rospy.Publisher:
    """A rospy publisher; ``queue_size=None`` is rospy's synchronous mode (serialized and written
    in publish(), no writer thread per connection), chosen here on purpose: no warning for it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SyntaxWarning)
        return rospy.Publisher(topic, msg_class, queue_size=queue_size, **kw)
