#version 330

vec4 _72;

layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(vec4(1.0).x, vec4(1.0).y, vec4(1.0).z, vec4(1.0).w);
}

