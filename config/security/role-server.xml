<!-- hppm DDS Security role "server" (hppmd): the allow rule make-pki.sh puts into the grant of
     every server identity. Reads plan requests and map uploads, writes replies, upload acks,
     the map registry and its status; reads the registry and the status of its peer servers
     (a late server takes the maps the others hold before it announces itself ready). -->
<publish>
  <topics>
    <topic>hppm/plan_reply</topic>
    <topic>hppm/map_ack</topic>
    <topic>hppm/map_registry</topic>
    <topic>hppm/server_status</topic>
  </topics>
</publish>
<subscribe>
  <topics>
    <topic>hppm/plan_request</topic>
    <topic>hppm/map_upload</topic>
    <topic>hppm/map_registry</topic>
    <topic>hppm/server_status</topic>
  </topics>
</subscribe>
