<?xml version="1.0"?>
<!-- DEFECT: the robot has no links at all -->
<robot name="empty">
</robot>
