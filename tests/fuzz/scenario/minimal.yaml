name: m
sumo: {net: net.xml}
ego: {route: edge0}
