<!-- hppm DDS Security role "map-operator": a planner-client that may also upload maps (writes
     map uploads, reads the servers' upload acks). -->
<publish>
  <topics>
    <topic>hppm/plan_request</topic>
    <topic>hppm/map_upload</topic>
  </topics>
</publish>
<subscribe>
  <topics>
    <topic>hppm/plan_reply</topic>
    <topic>hppm/map_ack</topic>
    <topic>hppm/map_registry</topic>
    <topic>hppm/server_status</topic>
  </topics>
</subscribe>
