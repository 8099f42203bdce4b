<!-- hppm DDS Security role "planner-client": writes plan requests, reads replies, the map
     registry and the servers' status. It cannot upload maps (no map_upload writer, no map_ack
     reader) and cannot write replies, registry entries or status. -->
<publish>
  <topics>
    <topic>hppm/plan_request</topic>
  </topics>
</publish>
<subscribe>
  <topics>
    <topic>hppm/plan_reply</topic>
    <topic>hppm/map_registry</topic>
    <topic>hppm/server_status</topic>
  </topics>
</subscribe>
