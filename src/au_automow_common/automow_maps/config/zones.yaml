# Zone parameters, loaded into the shared `field` namespace (field/...) so field_publisher,
# path_planner, cutter_control and cutting_coverage compute the same zones. Defaults and
# meanings: automow_maps.zones.ZoneParams (README table). Precedence: code default < this file
# < bringup YAML < launch argument.
map: ~/.ros/rosshaun/garden       # map basename; the perimeter file is <map>_perimeter.yaml
safety_offset: 0.30               # boundary -> safety zone (robot reference point) [m]
cut_offset: 0.27                  # boundary -> cut area (whole blade disc) [m]
no_go_margin: 0.25                # added to both offsets around no-go areas (robot body) [m]
