#version 330

in vec4 v_COLOR0;
in vec4 v_COLOR1;
in float v_FOG0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = mix(v_COLOR0 + v_COLOR1, vec4(0.5, 0.5, 0.5, 1.0), vec4(v_FOG0));
    gl_FragDepth = v_FOG0;
}

